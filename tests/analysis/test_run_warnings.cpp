// The warnings of analysis/run_warnings.h on hand-built RunResults: each one
// triggered just past its boundary and not triggered on it, so every verdict
// below follows from the construction.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "analysis/run_warnings.h"

namespace lwr {
namespace {

constexpr double kDt = 1e-3;

// n ticks at rest at q = 0 (the middle of every range below), task on the path.
RunResult quietRun(std::size_t n) {
  RunResult run;
  for (std::size_t k = 0; k < n; ++k) run.t.push_back(static_cast<double>(k) * kDt);
  run.q = run.qd = run.tau = run.tau_cmd = std::vector<Vec7>(n, Vec7::Zero());
  run.e_pos = run.e_ori = std::vector<Vec3>(n, Vec3::Zero());
  run.x = run.x_d = std::vector<Vec6>(n, Vec6::Zero());
  run.mode = std::vector<int>(n, 0);
  run.penetration = std::vector<Vec7>(n, Vec7::Zero());
  return run;
}

// Limits ±2 rad (joint 4: [-3, -1], not straddling 0), 2 rad/s, 100 N·m; 10 ticks of saturation allowed.
WarningContext context() {
  WarningContext w;
  w.q_min_rad = Vec7::Constant(-2.0);
  w.q_max_rad = Vec7::Constant(2.0);
  w.q_min_rad[3] = -3.0;
  w.q_max_rad[3] = -1.0;
  w.qd_max_rad_per_s = Vec7::Constant(2.0);
  w.tau_max_Nm = Vec7::Constant(100.0);
  w.checks.saturation_ticks = 10;
  return w;
}

// The run with joint 4 in the middle of its range [-3, -1].
RunResult centred(std::size_t n) {
  RunResult run = quietRun(n);
  for (Vec7& q : run.q) q[3] = -2.0;
  return run;
}

std::vector<std::string> warningsOf(const RunResult& run, const WarningContext& ctx = context()) {
  MetricsContext m = makeMetricsContext(ctx.qd_max_rad_per_s, ctx.q_min_rad, ctx.q_max_rad, ctx.tau_max_Nm);
  return runWarnings(run, computeMetrics(run, m), ctx);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(JointRatios, MeasuredFromTheMiddleOfTheRange) {
  EXPECT_DOUBLE_EQ(jointPositionRatio(-2.0, -3.0, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(jointPositionRatio(-1.0, -3.0, -1.0), 1.0);
  EXPECT_DOUBLE_EQ(jointPositionRatio(-3.0, -3.0, -1.0), 1.0);
  EXPECT_DOUBLE_EQ(jointPositionRatio(0.0, -3.0, -1.0), 2.0);  // 2 rad beyond the middle, half-range 1
  EXPECT_DOUBLE_EQ(jointPositionRatio(1.5, -2.0, 2.0), 0.75);  // symmetric: |q| / q_max
  EXPECT_TRUE(std::isnan(jointPositionRatio(0.0, 1.0, 1.0)));  // no range
}

// The Panda's joint 4, [-3.0718, -0.0698] rad: the metric is a number, not NaN,
// and equals the ratio the warnings use.
TEST(JointRatios, LimitsNotStraddlingZeroGiveANumber) {
  RunResult run = centred(20);
  WarningContext ctx = context();
  ctx.q_min_rad[3] = -3.0718;
  ctx.q_max_rad[3] = -0.0698;
  run.q[7][3] = -0.5;
  const MetricsContext m = makeMetricsContext(ctx.qd_max_rad_per_s, ctx.q_min_rad, ctx.q_max_rad, ctx.tau_max_Nm);
  const double metric = metricValue(computeMetrics(run, m), "max_joint_position_ratio");
  const double expected = std::abs(-0.5 - 0.5 * (-3.0718 - 0.0698)) / (0.5 * (-0.0698 + 3.0718));
  EXPECT_FALSE(std::isnan(metric));
  EXPECT_NEAR(metric, expected, 1e-15);
  const JointExtreme e = jointPositionExtreme(run, ctx.q_min_rad, ctx.q_max_rad);
  EXPECT_EQ(e.ratio, metric);
  EXPECT_EQ(e.joint, 4);
  EXPECT_DOUBLE_EQ(e.t_s, 7 * kDt);
  EXPECT_EQ(metricValue(jointLimitMetrics(run, ctx), "max_joint_position_ratio_joint"), 4.0);
}

TEST(RunWarnings, AQuietRunHasNone) {
  EXPECT_TRUE(warningsOf(centred(50)).empty());
  EXPECT_EQ(joinWarnings({}), "");
  EXPECT_EQ(joinWarnings({"a", "b"}), "a\nb");
}

TEST(RunWarnings, PositionAtTheLimitIsNoWarningBeyondItIs) {
  RunResult run = centred(50);
  run.q[10][6] = 2.0;  // exactly at joint 7's limit: ratio 1
  run.q[11][3] = -3.0;
  EXPECT_TRUE(warningsOf(run).empty());
  run.q[20][6] = std::nextafter(2.0, 3.0);
  run.q[30][2] = -2.5;  // joint 3: ratio 1.25, the worst
  const std::vector<std::string> w = warningsOf(run);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "joint 3 beyond its position limit: 1.25 times")) << w[0];
  EXPECT_TRUE(contains(w[0], "t = 0.0300 s")) << w[0];
  EXPECT_TRUE(contains(w[0], "also beyond: joints 7 (1.00)")) << w[0];
}

TEST(RunWarnings, AnEndStopBetweenTicksIsAWarning) {
  RunResult run = centred(50);
  run.events.push_back({0.0125, "stop_onset", 6, 2.0001});
  run.events.push_back({0.0127, "stop_loss", 6, 15.0});
  const std::vector<std::string> w = warningsOf(run);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "joint 6 at its end stop between controller ticks: 1 stop contact, first at "
                             "t = 0.0125 s")) << w[0];
  run.q[13][5] = 2.2;  // and seen on a tick: the position warning names the stop
  const std::vector<std::string> w2 = warningsOf(run);
  ASSERT_EQ(w2.size(), 1u);
  EXPECT_TRUE(contains(w2[0], "joint 6 beyond its position limit") && contains(w2[0], "at its end stop 1 time"))
      << w2[0];
}

TEST(RunWarnings, SpeedAtTheLimitIsNoWarningAboveItIs) {
  RunResult run = centred(50);
  run.qd[5][0] = -2.0;  // exactly the limit
  EXPECT_TRUE(warningsOf(run).empty());
  run.qd[8][4] = -5.0;  // joint 5: 2.5 times
  run.qd[9][0] = 2.1;
  const std::vector<std::string> w = warningsOf(run);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "joint 5 above its speed limit: 2.50 times it at t = 0.0080 s")) << w[0];
  EXPECT_TRUE(contains(w[0], "also above: joints 1 (1.05)")) << w[0];
  EXPECT_EQ(metricValue(jointLimitMetrics(run, context()), "max_joint_speed_ratio_joint"), 5.0);
}

TEST(RunWarnings, SaturationOnMoreTicksThanAllowed) {
  RunResult run = centred(50);
  for (std::size_t k = 20; k < 30; ++k) run.tau_cmd[k][1] = 150.0;  // 10 ticks: allowed
  run.tau_cmd[31][2] = 100.0;                                      // at the limit: not saturated
  EXPECT_TRUE(warningsOf(run).empty());
  run.tau_cmd[40][2] = -101.0;  // the 11th
  const std::vector<std::string> w = warningsOf(run);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "torque saturated on 11 ticks (more than checks.saturation_ticks = 10), first at "
                             "t = 0.0200 s; joints (ticks): 2 (10), 3 (1)")) << w[0];
}

TEST(RunWarnings, TaskNotCompletedWithoutAnAbortAskedFor) {
  RunResult run = centred(50);
  run.e_pos.back() = Vec3(0.0, 0.0, 0.002);  // 2 mm at the end: not completed
  std::vector<std::string> w = warningsOf(run);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "task not completed although no abort was asked for: final position error 2.0 mm"))
      << w[0];
  WarningContext aborting = context();
  aborting.abort_requested = true;  // reflex, stop, relax with r_abort: not completing is the request
  EXPECT_TRUE(warningsOf(run, aborting).empty());
  run.e_pos.back() = Vec3(0.0, 0.0, 0.00099);  // within 1 mm: completed
  EXPECT_TRUE(warningsOf(run).empty());
  run.e_pos.back() = Vec3(0.0, 0.0, 0.002);
  run.status = RunStatus::failure("integrator: test");  // the failure says more than the task
  EXPECT_TRUE(warningsOf(run).empty());
}

TEST(RunWarnings, AContactBetweenTwoTicksIsAWarning) {
  RunResult run = centred(50);
  run.events.push_back({run.t[10], "contact_onset", 4, 0.5});  // a tick exactly at the onset: seen
  run.events.push_back({run.t[10] + 4e-4, "contact_loss", 4, 0.1});
  run.events.push_back({run.t[20] - 4e-4, "contact_onset", 5, 0.5});  // a tick exactly at the loss: seen
  run.events.push_back({run.t[20], "contact_loss", 5, 0.1});
  EXPECT_TRUE(warningsOf(run).empty());
  run.events.push_back({0.030013, "contact_onset", 4, 0.5});  // 13 µs, between ticks 30 and 31
  run.events.push_back({0.030026, "contact_loss", 4, 0.1});
  const std::vector<std::string> w = warningsOf(run);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "contact too short for the controller to see: link 4 touched the obstacle for 13 us "
                             "at t = 0.030013 s")) << w[0];
  run.events.push_back({0.040013, "contact_onset", 5, 0.5});
  run.events.push_back({0.040020, "contact_loss", 5, 0.1});
  const std::vector<std::string> two = warningsOf(run);
  ASSERT_EQ(two.size(), 1u);
  EXPECT_TRUE(contains(two[0], "; 2 such contacts in all (links 4, 5)")) << two[0];
}

TEST(RunWarnings, InTheDocumentedOrder) {
  RunResult run = centred(50);
  run.q[3][0] = 2.5;
  run.qd[3][0] = 3.0;
  run.e_pos.back() = Vec3(0.01, 0.0, 0.0);
  const std::vector<std::string> w = warningsOf(run);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_TRUE(contains(w[0], "position limit") && contains(w[1], "speed limit") && contains(w[2], "task"));
}

}  // namespace
}  // namespace lwr
