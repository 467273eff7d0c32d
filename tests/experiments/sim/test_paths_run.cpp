// Paths other than the paper's line (trajectory.type waypoints and joint):
// the reference in the controller's task coordinates against finite
// differences and the model's kinematics, the line left bit for bit as it
// was, runs that follow a path (the flange at each waypoint at its time, the
// joint move ending at FK(q_final)), and the bad input the validation and
// the start checks refuse, each naming its option.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "experiments/scenario/option_error.h"
#include "experiments/scenario/options.h"
#include "experiments/scenario/scenario_warnings.h"
#include "experiments/sim/reference_path.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/start_checks.h"
#include "model/kinematics.h"
#include "model/task_pose.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

Scenario example() { return loadScenarioFile(std::string(LWR_SOURCE_DIR) + "/experiments/examples/waypoints.ini"); }

Pose startPose(const Scenario& sc, const Model& model) {
  Data d;
  forwardKinematics(model, d, sc.trajectory.q_initial);
  return flangePose(model, d);
}

// The rotation of ZYX angles φ: Rz(φ1) Ry(φ2) Rx(φ3).
Mat3 fromZYX(const Vec3& phi) {
  return (Eigen::AngleAxisd(phi[0], Vec3::UnitZ()) * Eigen::AngleAxisd(phi[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(phi[2], Vec3::UnitX())).toRotationMatrix();
}

// ẋ_d and ẍ_d of the six task coordinates against central differences of
// x_d and ẋ_d over the whole motion.
void expectConsistentDerivatives(const Reference& ref, double t0, double t1) {
  const double h = 1e-5;
  for (double t = t0 + 0.011; t < t1; t += 0.047) {
    const CartesianReference a = ref.at(t - h), b = ref.at(t + h), c = ref.at(t);
    EXPECT_LT(((b.taskPose() - a.taskPose()) / (2 * h) - c.taskVelocity()).norm(), 1e-6) << "t = " << t;
    EXPECT_LT(((b.taskVelocity() - a.taskVelocity()) / (2 * h) - c.taskAcceleration()).norm(), 1e-5) << "t = " << t;
  }
}

TEST(PathReference, WaypointsInTaskCoordinates) {
  const Scenario sc = example();
  const Model model = buildModel(test::defaultParams());
  const Pose start = startPose(sc, model);
  const auto ref = makeReference(sc, model, start.p, start.R);
  expectConsistentDerivatives(*ref, sc.trajectory.rest_before, sc.trajectory.rest_before + sc.trajectory.duration);
  // At each waypoint's time the task pose is the waypoint's: φ_d the ZYX
  // angles of R_i R_0ᵀ, R_i = Rz(yaw) Ry(pitch) Rx(roll) R_0 (frame start).
  for (int i = 0; i < 3; ++i) {
    const WaypointConfig& w = sc.waypointAt(i);
    const CartesianReference r = ref->at(sc.trajectory.rest_before + w.time);
    EXPECT_LT((r.p_m - (start.p + w.position)).norm(), 1e-12);
    const Mat3 R = fromZYX(Vec3(w.rpy[2], w.rpy[1], w.rpy[0]));
    EXPECT_LT((fromZYX(r.phi_rad) - (w.orientation == "rpy" ? R : Mat3::Identity())).norm(), 1e-12) << "waypoint " << i + 1;
  }
}

TEST(PathReference, JointMoveIsTheFlangeAlongQd) {
  Scenario sc;
  sc.trajectory.type = "joint";
  sc.trajectory.q_final = sc.trajectory.q_initial + (Vec7() << 0.3, 0.2, -0.2, 0.3, 0.25, -0.2, 0.4).finished();
  sc.trajectory.duration = 1.5;
  const Model model = buildModel(test::defaultParams());
  const Pose start = startPose(sc, model);
  const auto ref = makeReference(sc, model, start.p, start.R);
  const double t0 = sc.trajectory.rest_before, t1 = t0 + sc.trajectory.duration;
  expectConsistentDerivatives(*ref, t0, t1);
  Data d;
  forwardKinematics(model, d, sc.trajectory.q_final);
  const Pose end = flangePose(model, d);
  const CartesianReference r = ref->at(t1 + 0.05);
  EXPECT_LT((r.p_m - end.p).norm(), 1e-14);
  EXPECT_LT((fromZYX(r.phi_rad) * start.R - end.R).norm(), 1e-12);
  EXPECT_EQ(r.taskVelocity(), Vec6::Zero());
  EXPECT_LT((ref->at(t0).p_m - start.p).norm(), 1e-14);
  EXPECT_LT(ref->at(t0).phi_rad.norm(), 1e-12);
}

TEST(PathReference, LineIsUnchanged) {
  const Scenario sc;
  const Model model = buildModel(test::defaultParams());
  const Pose start = startPose(sc, model);
  const auto ref = makeReference(sc, model, start.p, start.R);
  const LineTrajectory line = makeLineTrajectory(sc.trajectory, start.p);
  for (double t = 0.0; t < 1.2; t += 0.01) {
    EXPECT_EQ(ref->at(t).taskPose(), line.at(t).taskPose());
    EXPECT_EQ(ref->at(t).taskAcceleration(), line.at(t).taskAcceleration());
    EXPECT_EQ(ref->at(t).phi_rad, Vec3::Zero());
  }
}

// The example's run: the flange passes each waypoint within 1 mm and 0.1°
// at its time (the plant's flange, recorded as x; the orientation through
// the geodesic angle of R_dᵀ R from the recorded ZYX angles) and ends on the
// last one at rest.
TEST(PathRun, FlangeReachesEveryWaypoint) {
  const Scenario sc = example();
  const RunResult r = runScenario(sc);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const Model model = buildModel(test::defaultParams());
  const Pose start = startPose(sc, model);
  const double dt = sc.controlPeriod();
  for (int i = 0; i < 3; ++i) {
    const WaypointConfig& w = sc.waypointAt(i);
    const auto k = static_cast<std::size_t>(std::lround((sc.trajectory.rest_before + w.time) / dt));
    const Vec3 target = start.p + w.position;
    EXPECT_LT((r.x[k].head<3>() - target).norm(), 1e-3) << "waypoint " << i + 1;
    const Mat3 R_target = w.orientation == "rpy" ? Mat3(fromZYX(Vec3(w.rpy[2], w.rpy[1], w.rpy[0])) * start.R) : start.R;
    const Eigen::AngleAxisd miss(R_target.transpose() * fromZYX(r.x[k].tail<3>()) * start.R);
    EXPECT_LT(std::abs(miss.angle()), 0.1 * M_PI / 180.0) << "waypoint " << i + 1;
  }
  EXPECT_LT(r.qd.back().norm(), 1e-2);  // at rest at the end
}

TEST(PathRun, JointMoveEndsAtTheFlangeOfQFinal) {
  Scenario sc;
  sc.obstacle.enabled = false;
  sc.trajectory.type = "joint";
  sc.trajectory.q_final = sc.trajectory.q_initial + (Vec7() << 0.3, 0.2, -0.2, 0.3, 0.25, -0.2, 0.4).finished();
  sc.trajectory.duration = 1.5;
  sc.trajectory.rest_after = 0.3;
  validateScenario(sc);
  const RunResult r = runScenario(sc);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const Model model = buildModel(test::defaultParams());
  Data d;
  forwardKinematics(model, d, r.q.back());
  const Pose end = flangePose(model, d);
  forwardKinematics(model, d, sc.trajectory.q_final);
  const Pose target = flangePose(model, d);
  EXPECT_LT((end.p - target.p).norm(), 1e-3);
  EXPECT_LT(std::abs(Eigen::AngleAxisd(end.R.transpose() * target.R).angle()), M_PI / 180.0);
}

// The message of the OptionError that f throws ("" if none).
template <class F>
std::string refusal(F f) {
  return test::thrownMessage<OptionError>(f);
}

std::string startRefusal(const Scenario& sc) {
  return refusal([&] { checkStart(sc, test::defaultParams(), test::defaultParams()); });
}

std::string validationRefusal(const std::string& name, const std::string& value, Scenario sc = example()) {
  return refusal([&] {
    setOption(sc, name, value);
    validateScenario(sc);
  });
}

bool starts(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

TEST(PathChecks, ValidationNamesTheOption) {
  EXPECT_TRUE(starts(validationRefusal("trajectory.length", "0.5"), "trajectory.length: set, but trajectory.type waypoints"));
  EXPECT_TRUE(starts(validationRefusal("waypoint.2.position", "0,0.1,0", Scenario()), "waypoint.2.position: set, but trajectory.type line has no waypoints"));
  EXPECT_TRUE(starts(validationRefusal("waypoint.2.time", "0.5"), "waypoint.2.time: waypoint 2 at 0.5 s is not after waypoint 1"));
  EXPECT_TRUE(starts(validationRefusal("waypoint.3.time", "3"), "waypoint.3.time: 3 s is after the end of the motion"));
  EXPECT_TRUE(starts(validationRefusal("waypoint.5.enabled", "true"), "waypoint.5.enabled: waypoint 5 is enabled but waypoint 4 is not"));
  EXPECT_TRUE(starts(validationRefusal("waypoint.3.rpy", "0,0,1"), "waypoint.3.rpy: set, but waypoint.3.orientation is start"));
  EXPECT_TRUE(starts(validationRefusal("waypoint.enabled", "false"), "waypoint.enabled: false"));
  EXPECT_TRUE(starts(validationRefusal("trajectory.type", "spiral"), "trajectory.type"));
  EXPECT_EQ(validationRefusal("trajectory.timing", "segment"), "");
  // A waypoint set up but not enabled is not on the path: a warning of the run, as for obstacles.
  Scenario forgot = example();
  setOption(forgot, "waypoint.5.position", "0.1,0.2,0.3");
  validateScenario(forgot);
  const std::vector<std::string> w = scenarioWarnings(forgot);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(starts(w[0], "waypoint.5.position is set, but waypoint.5.enabled is false")) << w[0];
  EXPECT_TRUE(scenarioWarnings(example()).empty());
}

TEST(PathChecks, StartChecksAlongThePath) {
  EXPECT_EQ(startRefusal(example()), "");
  Scenario far = example();
  far.waypoint_extra[0].position = Vec3(0.1, 1.5, 0.0);  // 1.5 m beside the start: beyond the arm's reach
  const std::string m = startRefusal(far);
  EXPECT_TRUE(starts(m, "waypoint.2.position: the path from waypoint 1 to waypoint 2 leaves the reachable poses")) << m;
  Scenario pitch = example();
  pitch.waypoint.rpy = Vec3(0.0, 1.4, 0.0);  // 80° about y
  // R R_0ᵀ = Ry(1.4) at waypoint 1: a pitch of 1.4 rad = 80.2°.
  EXPECT_TRUE(starts(startRefusal(pitch), "waypoint.rpy: the path to waypoint 1 turns the flange to a ZYX pitch of 80.2 deg"))
      << startRefusal(pitch);
  pitch.waypoint.rpy = Vec3(0.0, 1.2, 0.0);  // 68.8°: within the bound (though out of this arm's reach there)
  EXPECT_TRUE(startRefusal(pitch).find("pitch") == std::string::npos) << startRefusal(pitch);

  Scenario joint;
  joint.trajectory.type = "joint";
  joint.trajectory.q_final = joint.trajectory.q_initial;
  joint.trajectory.q_final[3] = 2.2;  // joint 4's limit is 2.094 rad
  EXPECT_TRUE(starts(startRefusal(joint), "trajectory.q_final: joint 4 at 2.2 rad is beyond its upper limit")) << startRefusal(joint);
  joint.trajectory.q_final[3] = joint.trajectory.q_initial[3] + 1.5;
  joint.trajectory.duration = 0.5;  // (15/8) 1.5 / 0.5 = 5.6 rad/s
  EXPECT_TRUE(starts(startRefusal(joint), "trajectory.duration: the joint move reaches 5.625 rad/s on joint 4")) << startRefusal(joint);
  joint.trajectory.duration = 3.0;
  EXPECT_EQ(startRefusal(joint), "");
}

}  // namespace
}  // namespace lwr
