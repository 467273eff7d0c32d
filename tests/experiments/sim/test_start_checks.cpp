// The start checks (experiments/sim/start_checks.h) and what runScenario does
// with the warnings (checks.strict), on the default model. Geometry is
// checked against closed forms: a point's distance to a segment for the
// overlap, the reach of the shoulder-elbow-wrist chain (d3 + d5) for the line
// that leaves the workspace.
#include <gtest/gtest.h>

#include <string>

#include "analysis/metrics.h"
#include "experiments/scenario/option_error.h"
#include "experiments/scenario/scenario_warnings.h"
#include "experiments/sim/run_failure.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/start_checks.h"
#include "model/kinematics.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

const LwrParameters& model() { return test::defaultParams(); }

// The message of the OptionError that f throws ("" if none).
template <class F>
std::string refusal(F f) {
  return test::thrownMessage<OptionError>(f);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// 0.4 s of simulated time: the short line of the app tests.
Scenario shortRun() {
  Scenario sc;
  sc.trajectory.duration = 0.3;
  sc.trajectory.rest_before = 0.05;
  sc.trajectory.rest_after = 0.05;
  sc.trajectory.length = 0.4;
  return sc;
}

// Link 4's capsule axis at q_initial, world frame.
struct Segment {
  Vec3 a, b;
};
Segment link4Axis(const Scenario& sc) {
  const Model m = buildModel(model());
  Data d;
  forwardKinematics(m, d, sc.trajectory.q_initial);
  const Pose X = linkPose(m, d, 3);
  const CollisionCapsule& c = model().capsules[3];
  return {X.p + X.R * c.p0_m, X.p + X.R * c.p1_m};
}

// A sphere centre at `distance` from the middle of link 4's axis, perpendicular to it (upwards).
Vec3 besideLink4(const Scenario& sc, double distance) {
  const Segment s = link4Axis(sc);
  const Vec3 u = (s.b - s.a).normalized();
  const Vec3 up = (Vec3::UnitZ() - Vec3::UnitZ().dot(u) * u).normalized();
  return 0.5 * (s.a + s.b) + distance * up;
}

TEST(StartChecks, InitialConfigurationBeyondALimitIsRefused) {
  Scenario sc;
  sc.trajectory.q_initial[6] = 3.2;  // joint 7, limit 2.96706 rad
  const std::string msg = refusal([&] { checkStart(sc, model(), model()); });
  EXPECT_TRUE(contains(msg, "trajectory.q_initial: joint 7 at 3.2 rad is beyond its upper limit 2.96706 rad")) << msg;
  sc.trajectory.q_initial[6] = model().q_max_rad[6];  // at the limit: allowed
  EXPECT_EQ(refusal([&] { checkInitialConfiguration(sc, model()); }), "");
  sc.trajectory.q_initial[1] = std::nextafter(model().q_min_rad[1], -10.0);
  EXPECT_TRUE(contains(refusal([&] { checkInitialConfiguration(sc, model()); }), "joint 2"));
}

TEST(StartChecks, ASphereOverlappingLink4IsRefusedUnlessAllowed) {
  Scenario sc;
  const double touching = model().capsules[3].radius_m + sc.obstacle.radius;
  sc.obstacle.center = besideLink4(sc, touching - 0.010);  // 10 mm overlap by construction
  const std::vector<StartContact> contacts = startContacts(sc, model());
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].link, 4);
  EXPECT_NEAR(contacts[0].depth_m, 0.010, 1e-12);
  const std::string msg = refusal([&] { checkStart(sc, model(), model()); });
  EXPECT_TRUE(contains(msg, "obstacle.center:") && contains(msg, "overlaps link 4 by 10.0 mm at t = 0")) << msg;
  EXPECT_TRUE(contains(msg, "checks.allow_start_in_contact")) << msg;

  sc.obstacle.enabled = false;  // no sphere, no contact
  EXPECT_TRUE(startContacts(sc, model()).empty());
  sc.obstacle.enabled = true;
  sc.obstacle.center = besideLink4(sc, touching + 1e-4);  // 0.1 mm apart
  EXPECT_TRUE(startContacts(sc, model()).empty());
}

TEST(StartChecks, AnAllowedStartInContactRuns) {
  Scenario sc = shortRun();
  sc.obstacle.center = besideLink4(sc, model().capsules[3].radius_m + sc.obstacle.radius - 0.005);
  EXPECT_THROW(runScenario(sc), OptionError);
  sc.checks.allow_start_in_contact = true;
  const RunResult run = runScenario(sc);
  ASSERT_GT(run.numTicks(), 0u);
  EXPECT_NEAR(run.penetration[0][3], 0.005, 1e-9) << "row 0 records the pre-loaded overlap";
}

// The wrist centre of the flange pose at arc length s, and its distance to the shoulder (joint 2's axis).
double wristReach(const Scenario& sc, double s) {
  const Model m = buildModel(model());
  Data d;
  forwardKinematics(m, d, sc.trajectory.q_initial);
  const Pose f = flangePose(m, d);
  const Vec3 flange = f.p + sc.trajectory.start_offset + s * sc.trajectory.direction.normalized();
  const Vec3 wrist = flange - model().flange_offset_m * f.R.col(2);
  return (wrist - Vec3(0.0, 0.0, model().dh[0].d_m)).norm();
}

TEST(StartChecks, ALineOutOfReachIsRefused) {
  Scenario sc;
  sc.trajectory.direction = Vec3(1.0, 0.0, 0.0);
  sc.trajectory.length = 0.6;
  sc.trajectory.duration = 0.3;
  const PathReach r = pathReach(sc, model(), model());
  EXPECT_FALSE(r.reachable);
  // The arm's reach from the shoulder to the wrist centre is d3 + d5: the
  // first missed pose lies beyond it, the last reached one within it.
  const double reach = model().dh[2].d_m + model().dh[4].d_m;
  EXPECT_GT(wristReach(sc, r.s_missed_m), reach - 1e-3);
  EXPECT_LE(wristReach(sc, r.s_reached_m), reach);
  EXPECT_NEAR(r.s_missed_m - r.s_reached_m, 0.01, 1e-12);
  const std::string msg = refusal([&] { checkStart(sc, model(), model()); });
  EXPECT_TRUE(contains(msg, "trajectory.length: the line of 0.6 m along trajectory.direction (1, 0, 0)")) << msg;
  EXPECT_TRUE(contains(msg, "cannot be reached")) << msg;

  Scenario offset;
  offset.trajectory.start_offset = Vec3(1.0, 0.0, 0.0);  // the start itself out of reach
  EXPECT_TRUE(contains(refusal([&] { checkStart(offset, model(), model()); }), "trajectory.start_offset:"));
}

TEST(StartChecks, AReachableLinePassesWithoutWarnings) {
  const Scenario sc = shortRun();
  const PathReach r = pathReach(sc, model(), model());
  EXPECT_TRUE(r.reachable);
  EXPECT_EQ(r.samples, 41);
  EXPECT_DOUBLE_EQ(r.s_reached_m, 0.4);
  EXPECT_TRUE(std::isnan(r.s_branch_m));
  EXPECT_NO_THROW(checkStart(sc, model(), model()));
}

// The earlier default start pose (tool yaw 0, joint 7 at 2.35 rad) needs
// joint 7 past its limit along the default line (its runs took it to 1.41 of
// its half-range): the poses are reachable, but only on another branch, so
// the start is refused.
TEST(StartChecks, ALineFollowedOnlyPastJoint7sLimitIsRefused) {
  Scenario sc;
  sc.trajectory.q_initial << -0.543, -0.9413, -0.3881, 0.7153, 0.3113, -1.5245, 2.3474;
  sc.obstacle.center = Vec3(0.3632, -0.1331, 0.6502);  // that scene's sphere, clear of the arm at t = 0
  const PathReach r = pathReach(sc, model(), model());
  EXPECT_TRUE(r.reachable);
  EXPECT_EQ(r.branch_joint, 7);
  EXPECT_GT(r.branch_q_rad, model().q_max_rad[6]);
  EXPECT_GT(r.s_branch_m, 0.5);
  EXPECT_LT(r.s_branch_m, sc.trajectory.length);
  const std::string why = refusal([&] { checkStart(sc, model(), model()); });
  EXPECT_TRUE(contains(why, "trajectory.q_initial: ")) << why;
  EXPECT_TRUE(contains(why, "joint 7 would need")) << why;
}

// The default scene (docs/simulation.md, "Scene") follows its whole line
// inside the limits, on the branch it starts on.
TEST(StartChecks, TheDefaultLineIsFollowedInsideTheLimits) {
  const Scenario sc;
  const PathReach r = pathReach(sc, model(), model());
  EXPECT_TRUE(r.reachable);
  EXPECT_TRUE(std::isnan(r.s_branch_m));
  EXPECT_NO_THROW(checkStart(sc, model(), model()));
}

TEST(StartChecks, TheCheckerKeepsEachVerdict) {
  Scenario sc;
  sc.trajectory.q_initial[6] = 3.2;
  StartChecker checker;
  const std::string first = refusal([&] { checker.check(sc); });
  EXPECT_TRUE(contains(first, "trajectory.q_initial"));
  sc.obstacle.stiffness = 3e4;  // not read by the checks: the same verdict
  EXPECT_EQ(refusal([&] { checker.check(sc); }), first);
  sc.trajectory.q_initial[6] = Scenario{}.trajectory.q_initial[6];
  EXPECT_EQ(refusal([&] { checker.check(sc); }), "");
  // The line's verdict is kept, the obstacle is checked per case.
  sc.obstacle.center = besideLink4(sc, 0.1);
  EXPECT_TRUE(contains(refusal([&] { checker.check(sc); }), "obstacle.center: "));
  Scenario far = shortRun();
  far.trajectory.direction = Vec3(1.0, 0.0, 0.0);  // out of reach at 7 cm
  EXPECT_TRUE(contains(refusal([&] { checker.check(far); }), "trajectory.length: "));
  far.obstacle.stiffness = 2e4;
  EXPECT_TRUE(contains(refusal([&] { checker.check(far); }), "trajectory.length: "));
}

TEST(StartChecks, ThePaperTestsHaveNoSettingThatDoesNothing) {
  for (const Scenario& sc : paperTests(Scenario{})) EXPECT_TRUE(scenarioWarnings(sc).empty()) << sc.name;
}

TEST(Strict, AWarningFailsTheRunAndTheWarningsAreStored) {
  Scenario sc = shortRun();
  sc.strategy.kind = "nullspace";
  sc.monitor.r_relax = 3.0;  // does nothing with nullspace: the first warning
  const RunResult lenient = runScenario(sc);
  EXPECT_TRUE(lenient.status.ok()) << lenient.status.text();
  const double n = metricValue(lenient.metrics, "num_warnings");
  EXPECT_GE(n, 1.0);
  std::string text;
  for (const auto& [k, v] : lenient.text_metrics)
    if (k == "warnings") text = v;
  EXPECT_EQ(static_cast<double>(std::count(text.begin(), text.end(), '\n') + 1), n);
  EXPECT_EQ(text.rfind("monitor.r_relax = 3 N*m does nothing with strategy nullspace", 0), 0u) << text;

  sc.checks.strict = true;
  const RunResult strict = runScenario(sc);
  EXPECT_EQ(strict.status.text().rfind("failed: strict: monitor.r_relax = 3 N*m does nothing", 0), 0u)
      << strict.status.text();
  EXPECT_EQ(strict.q, lenient.q) << "strict judges the run, it does not change it";
}

TEST(RunFailure, RunawayNamesTheJointAndTheContact) {
  Vec7 qd = Vec7::Zero();
  qd[3] = -123.0;
  ContactSnapshot contact;
  contact.links[3].penetration_m = 0.012;
  EXPECT_EQ(runawayReason(0.026, qd, 100.0, &contact),
            "runaway joint speed: joint 4 at 123 rad/s at t = 0.0260 s (the simulation stops above 100 rad/s); "
            "in contact then: link 4 (12.0 mm deep)");
  EXPECT_TRUE(contains(runawayReason(0.026, qd, 100.0, nullptr), "in contact then: no link"));
}

}  // namespace
}  // namespace lwr
