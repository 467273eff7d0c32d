// The run metrics of docs/schema.md on hand-built RunResults: every series
// starts at zero and each test writes in the few samples that define its
// answer, so every expected number below follows from the construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "tests/analysis/synthetic_run.h"

namespace lwr {
namespace {

using test::kDt;
using test::metric;
using test::quietRun;
using test::testContext;
using test::touch;
constexpr double kPi = 3.14159265358979323846;

// --- Contact episodes from the rows (a run without contact events) ---------

// Pulse A: ticks 100..109, link 5 grazes from tick 100 (2 N), link 4 enters at
// tick 101 and peaks at 30 N at tick 105. Ticks 110..112 free (3 ms).
// Pulse B: ticks 113..119 on link 4, at most 12 N. Ticks 120..139 free (20 ms).
// Pulse C: ticks 140..149 on link 5, at most 8 N.
RunResult threePulseRun() {
  RunResult run = quietRun(300);
  for (std::size_t k = 100; k <= 109; ++k) touch(run, k, 5, 2.0);
  for (std::size_t k = 101; k <= 109; ++k) touch(run, k, 4, 10.0);
  touch(run, 105, 4, 30.0);
  for (std::size_t k = 113; k <= 119; ++k) touch(run, k, 4, 12.0);
  for (std::size_t k = 140; k <= 149; ++k) touch(run, k, 5, 8.0);
  // Speeds at link 4's first penetrating tick (101), decoys one tick earlier.
  run.penetration_rate[101][3] = 1.1;
  run.penetration_rate[100][3] = 9.0;
  return run;
}

TEST(ContactEpisodes, RowFallbackMergesGapsShorterThanTheMergeGap) {
  const RunResult run = threePulseRun();
  const std::vector<ContactEpisode> e = contactEpisodes(run, 0.005);
  ASSERT_EQ(e.size(), 2u);  // A and B (3 ms apart) merged; C 20 ms later

  EXPECT_EQ(e[0].onset_s, run.t[100]);
  EXPECT_EQ(e[0].loss_s, run.t[120]);  // the first tick without contact
  EXPECT_EQ(e[0].peak_time_s, run.t[105]);
  EXPECT_EQ(e[0].peak_link, 4);
  EXPECT_NEAR(e[0].peak_force_N, 30.0, 1e-12);
  EXPECT_EQ(e[0].peak_link_first_tick, 101u);
  EXPECT_EQ(e[0].links_mask, (1u << 3) | (1u << 4));
  EXPECT_EQ(e[0].contacts.size(), 3u);  // link 5 100..109, link 4 101..109 and 113..119

  EXPECT_EQ(e[1].onset_s, run.t[140]);
  EXPECT_EQ(e[1].loss_s, run.t[150]);
  EXPECT_EQ(e[1].peak_link, 5);
  EXPECT_NEAR(e[1].peak_force_N, 8.0, 1e-12);
  EXPECT_EQ(e[1].links_mask, 1u << 4);
}

TEST(ContactEpisodes, RowFallbackWithoutMergingKeepsEveryPulse) {
  const RunResult run = threePulseRun();
  const std::vector<ContactEpisode> e = contactEpisodes(run, 0.0);
  ASSERT_EQ(e.size(), 3u);  // links 4 and 5 overlap in A: one impact even without a merge gap
  EXPECT_EQ(e[0].loss_s, run.t[110]);
  EXPECT_EQ(e[1].onset_s, run.t[113]);
  EXPECT_EQ(e[1].peak_link, 4);
  EXPECT_NEAR(e[1].peak_force_N, 12.0, 1e-12);
}

TEST(ContactEpisodes, RowFallbackRunEndingInContactEndsItsEpisodeAtTheLastTick) {
  RunResult run = quietRun(50);
  for (std::size_t k = 45; k < 50; ++k) touch(run, k, 7, 1.0);
  touch(run, 49, 7, 3.0);  // the last row is inside the open contact
  const std::vector<ContactEpisode> e = contactEpisodes(run, 0.005);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].onset_s, run.t[45]);
  EXPECT_EQ(e[0].loss_s, run.t[49]);
  EXPECT_TRUE(e[0].open_at_end);
  EXPECT_NEAR(e[0].peak_force_N, 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(e[0].impulse_Ns));  // no events, no values
  EXPECT_EQ(e[0].peak_link, 7);
}

TEST(LinksHit, StringAndMask) {
  const RunResult run = threePulseRun();
  EXPECT_EQ(linksHitString(run), "4,5");
  EXPECT_EQ(linksHitMask(run), 24u);  // bits 3 and 4
  EXPECT_EQ(linksHitString(quietRun(10)), "");
  EXPECT_EQ(linksHitMask(quietRun(10)), 0u);
}

TEST(Metrics, ContactMetricsOfThreePulses) {
  const RunResult run = threePulseRun();
  std::vector<Vec7> speed(run.numTicks(), Vec7::Zero());
  speed[101][3] = 2.3;
  speed[100][3] = 9.0;  // decoy: link 4 is not yet in contact
  speed[105][3] = 9.0;  // decoy: the peak tick is not the onset
  MetricsContext ctx = testContext();
  ctx.contact_point_speed_m_per_s = &speed;
  const MetricList m = computeMetrics(run, ctx);

  EXPECT_NEAR(metric(m, "peak_contact_force_N"), 30.0, 1e-12);
  EXPECT_DOUBLE_EQ(metric(m, "impact_speed_m_per_s"), 2.3);
  EXPECT_DOUBLE_EQ(metric(m, "impact_speed_normal_m_per_s"), 1.1);
  EXPECT_DOUBLE_EQ(metric(m, "first_contact_s"), run.t[100]);
  EXPECT_EQ(metric(m, "num_impacts"), 2.0);
  EXPECT_EQ(metric(m, "links_hit_mask"), 24.0);
  EXPECT_EQ(metric(m, "peak_contact_link"), 4.0);
  EXPECT_DOUBLE_EQ(metric(m, "peak_contact_time_s"), run.t[105]);
}

TEST(Metrics, ImpactSpeedIsNaNWithoutThePointSpeedSeries) {
  const MetricList m = computeMetrics(threePulseRun(), testContext());
  EXPECT_TRUE(std::isnan(metric(m, "impact_speed_m_per_s")));
  EXPECT_DOUBLE_EQ(metric(m, "impact_speed_normal_m_per_s"), 1.1);
}

TEST(Metrics, NoContact) {
  const MetricList m = computeMetrics(quietRun(100), testContext());
  EXPECT_EQ(metric(m, "peak_contact_force_N"), 0.0);
  EXPECT_TRUE(std::isnan(metric(m, "impact_speed_normal_m_per_s")));
  EXPECT_TRUE(std::isnan(metric(m, "first_contact_s")));
  EXPECT_EQ(metric(m, "num_impacts"), 0.0);
  EXPECT_EQ(metric(m, "links_hit_mask"), 0.0);
  EXPECT_TRUE(std::isnan(metric(m, "detection_delay_s")));
  EXPECT_TRUE(std::isnan(metric(m, "peak_contact_link")));
}

// --- Detection, modes, rest ---------------------------------------------------

TEST(Metrics, DetectionDelayIsFirstThresholdCrossingMinusFirstContact) {
  RunResult run = quietRun(300);
  touch(run, 200, 4, 5.0);
  // r_low = 1 % of τ_max: 1 N·m on joint 3. 0.9 is below, 1.5 above.
  run.r[203][2] = 0.9;
  run.r[205][2] = -1.5;
  run.r[250][0] = 7.5;  // far above r_low,1 = 2, and the largest |r|
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_DOUBLE_EQ(metric(m, "detection_time_s"), run.t[205]);
  EXPECT_DOUBLE_EQ(metric(m, "detection_delay_s"), run.t[205] - run.t[200]);
  EXPECT_EQ(metric(m, "max_abs_residual_Nm"), 7.5);
}

TEST(Metrics, FalseAlarmGivesANegativeDelay) {
  RunResult run = quietRun(300);
  run.r[50][6] = 0.5;  // r_low,7 = 0.4
  touch(run, 200, 4, 5.0);
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_DOUBLE_EQ(metric(m, "detection_delay_s"), run.t[50] - run.t[200]);
  // The real collision: r_low,7 is crossed again 3 ticks after the contact.
  EXPECT_TRUE(std::isnan(metric(m, "contact_detection_delay_s")));  // never crossed after contact yet
  run.r[203][6] = -0.45;
  const MetricList m2 = computeMetrics(run, testContext());
  EXPECT_DOUBLE_EQ(metric(m2, "contact_detection_delay_s"), run.t[203] - run.t[200]);
  EXPECT_DOUBLE_EQ(metric(m2, "detection_delay_s"), run.t[50] - run.t[200]);  // unchanged
}

TEST(Metrics, RelaxAndAbortTimesAreFirstTicksInThoseModes) {
  RunResult run = quietRun(100);
  run.mode[30] = 1;
  run.mode[40] = run.mode[41] = 2;
  run.mode[42] = 1;
  run.mode[43] = 2;
  std::fill(run.mode.begin() + 60, run.mode.end(), 3);
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_DOUBLE_EQ(metric(m, "relax_time_s"), run.t[40]);
  EXPECT_DOUBLE_EQ(metric(m, "abort_time_s"), run.t[60]);
}

TEST(Metrics, NoRelaxNoAbort) {
  const MetricList m = computeMetrics(quietRun(100), testContext());
  EXPECT_TRUE(std::isnan(metric(m, "relax_time_s")));
  EXPECT_TRUE(std::isnan(metric(m, "abort_time_s")));
}

TEST(Metrics, RestTimeStartsTheFinalStretchBelowTheRestSpeed) {
  RunResult run = quietRun(100);
  for (std::size_t k = 0; k < 80; ++k) run.qd[k][1] = 0.5;
  for (std::size_t k = 80; k < 100; ++k) run.qd[k][1] = -0.005;
  EXPECT_DOUBLE_EQ(metric(computeMetrics(run, testContext()), "rest_time_s"), run.t[80]);

  run.qd[90][5] = 0.01;  // exactly the rest speed: not "below"
  EXPECT_DOUBLE_EQ(metric(computeMetrics(run, testContext()), "rest_time_s"), run.t[91]);

  run.qd[99][0] = -0.02;  // moving at the end: never at rest
  EXPECT_TRUE(std::isnan(metric(computeMetrics(run, testContext()), "rest_time_s")));
}

TEST(Metrics, RestTimeOfARunThatNeverMovesIsItsStart) {
  const RunResult run = quietRun(10);
  EXPECT_DOUBLE_EQ(metric(computeMetrics(run, testContext()), "rest_time_s"), run.t[0]);
}

// --- Torques and limits -------------------------------------------------------

TEST(Metrics, SaturatedTicksCountCommandsAboveTheLimit) {
  RunResult run = quietRun(100);
  run.tau_cmd[10][5] = 45.0;  // τ_max,6 = 40
  run.tau_cmd[11][5] = -41.0;
  run.tau_cmd[20][0] = -250.0;  // τ_max,1 = 200 ...
  run.tau_cmd[20][6] = 50.0;    // ... two joints, one tick
  run.tau_cmd[30][2] = 100.0;   // exactly at τ_max,3: not saturated
  run.tau[20][0] = -200.0;
  run.tau[25][3] = 150.0;  // the applied torque is not checked against limits
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_EQ(metric(m, "saturated_ticks"), 3.0);
  EXPECT_EQ(metric(m, "max_abs_torque_Nm"), 200.0);
}

TEST(Metrics, JointSpeedAndPositionRatios) {
  RunResult run = quietRun(100);
  run.qd[30][3] = -1.5;  // q̇_max,4 = 1: ratio 1.5
  run.qd[40][0] = 2.0;   // q̇_max,1 = 2: ratio 1
  run.q[10][1] = -1.8;   // range [-2, 2.5]: middle 0.25, half-range 2.25, ratio 2.05 / 2.25
  run.q[11][1] = 2.0;    // ratio 1.75 / 2.25
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_DOUBLE_EQ(metric(m, "max_joint_speed_ratio"), 1.5);
  EXPECT_DOUBLE_EQ(metric(m, "max_joint_position_ratio"), 2.05 / 2.25);
}

TEST(Metrics, LimitsLeftUnsetGiveNaN) {
  RunResult run = quietRun(10);
  const MetricList m = computeMetrics(run, MetricsContext{});
  EXPECT_TRUE(std::isnan(metric(m, "saturated_ticks")));
  EXPECT_TRUE(std::isnan(metric(m, "max_joint_speed_ratio")));
  EXPECT_TRUE(std::isnan(metric(m, "max_joint_position_ratio")));
  EXPECT_TRUE(std::isnan(metric(m, "detection_time_s")));
}

// x_d at φ_d = 0: a 0.2 rad tilt about y at tick 30, 0.001 rad about z at the end.
RunResult orientationRun() {
  RunResult run = quietRun(100);
  run.x[30].tail<3>() = Vec3(0.0, 0.2, 0.0);
  run.x[99].tail<3>() = Vec3(0.001, 0.0, 0.0);
  for (std::size_t k = 0; k < run.numTicks(); ++k) run.e_ori[k] = run.x_d[k].tail<3>() - run.x[k].tail<3>();
  return run;
}

TEST(Metrics, OrientationErrorsFromXAndXd) {
  const MetricList m = computeMetrics(orientationRun(), testContext());
  EXPECT_NEAR(metric(m, "max_orientation_error_rad"), 0.2, 1e-15);
  EXPECT_NEAR(metric(m, "final_orientation_error_rad"), 0.001, 1e-15);
}

TEST(Metrics, OrientationErrorsFallBackToEOri) {
  RunResult run = orientationRun();
  run.x.clear();
  run.x_d.clear();
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_NEAR(metric(m, "max_orientation_error_rad"), 0.2, 1e-15);
  EXPECT_NEAR(metric(m, "final_orientation_error_rad"), 0.001, 1e-15);
}

TEST(Metrics, OrientationErrorAgainstANonZeroDesiredOrientation) {
  RunResult run = quietRun(10);
  for (auto& xd : run.x_d) xd.tail<3>() = Vec3(kPi - 0.05, 0.0, 0.0);
  for (auto& x : run.x) x.tail<3>() = Vec3(-kPi + 0.05, 0.0, 0.0);  // 0.1 rad away, across the wrap
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_NEAR(metric(m, "max_orientation_error_rad"), 0.1, 1e-14);
}

TEST(Metrics, PositionErrors) {
  RunResult run = quietRun(100);
  run.e_pos[50] = Vec3(0.003, -0.004, 0.0);  // 5 mm
  run.e_pos[99] = Vec3(0.0, 0.0, 2e-4);
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_NEAR(metric(m, "max_position_error_m"), 0.005, 1e-15);
  EXPECT_DOUBLE_EQ(metric(m, "final_position_error_m"), 2e-4);
}

// --- Task completion ------------------------------------------------------------

// Ends 0.2 mm and 0.001 rad off, never aborted: completed.
RunResult completedRun() {
  RunResult run = orientationRun();
  run.e_pos[99] = Vec3(0.0, 2e-4, 0.0);
  return run;
}

TEST(Metrics, TaskCompleted) {
  EXPECT_EQ(metric(computeMetrics(completedRun(), testContext()), "task_completed"), 1.0);
}

TEST(Metrics, TaskNotCompletedWhenFarFromTheGoal) {
  RunResult run = completedRun();
  run.e_pos[99] = Vec3(0.0, 2e-3, 0.0);  // 2 mm
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "task_completed"), 0.0);

  run = completedRun();
  run.x[99].tail<3>() = Vec3(0.0, 0.0, 0.02);  // 1.15°
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "task_completed"), 0.0);
}

TEST(Metrics, TaskNotCompletedWhenAbortedOrFailed) {
  RunResult run = completedRun();
  run.mode[50] = 3;
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "task_completed"), 0.0);

  run = completedRun();
  run.status = RunStatus::failure("integrator");
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "task_completed"), 0.0);
}

// --- Edge cases and the contract -------------------------------------------------

// Detections (rising edges of |r_j| > r_low,j; r_low,1 = 2 N·m here) count as
// false alarms when no link touched in the preceding 50 ms.
TEST(Metrics, FalseAlarmsAndFreeMotionResidual) {
  RunResult run = quietRun(300);
  for (std::size_t k = 0; k < 300; ++k) run.r[k][2] = 0.2;  // a steady 0.2 N·m on joint 3
  for (std::size_t k = 20; k <= 22; ++k) run.r[k][0] = 3.0;  // alarm 1: no contact before
  for (std::size_t k = 100; k <= 120; ++k) touch(run, k, 4, 10.0);
  for (std::size_t k = 105; k <= 110; ++k) run.r[k][0] = 3.0;  // a true detection
  run.r[165][0] = 3.0;  // 45 ms after the last contact tick (120): not a false alarm
  run.r[180][0] = 3.0;  // 60 ms after: alarm 2
  run.r[181][0] = 3.0;  // the same alarm (no new rising edge)
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_EQ(metric(m, "false_alarm_count"), 2.0);
  // Without contact events the contact lasts until the first tick without it
  // (121): free ticks 0..99 and 172..299 (228); above r_low,1 among them: 20..22 and 180, 181.
  EXPECT_DOUBLE_EQ(metric(m, "false_alarm_tick_fraction"), 5.0 / 228.0);
  // Free motion: ticks with no contact in the preceding 50 ms (not 100..171).
  // Joint 3 carries 0.2 N·m throughout; joint 1 has 3 N·m on 5 of the 228 free ticks.
  EXPECT_NEAR(metric(m, "free_motion_residual_rms_Nm_3"), 0.2, 1e-15);
  EXPECT_NEAR(metric(m, "free_motion_residual_rms_Nm_1"), std::sqrt(5 * 9.0 / 228), 1e-12);
  EXPECT_EQ(metric(m, "free_motion_residual_rms_Nm_2"), 0.0);
}

// The detection metrics judge on the run's per-tick thresholds r_low when it
// has them (dynamic thresholds), and apply the monitor's spike rejection.
// r_low,1 = 2 N·m; contact on ticks 100..120.
TEST(Metrics, DetectionUsesPerTickThresholdsAndSpikeTicks) {
  RunResult run = quietRun(300);
  for (std::size_t k = 20; k <= 22; ++k) run.r[k][0] = 3.0;  // a pulse of 3 ticks
  run.r[50][0] = 3.0;                                        // a spike of 1 tick
  for (std::size_t k = 100; k <= 120; ++k) touch(run, k, 4, 10.0);
  for (std::size_t k = 104; k <= 110; ++k) run.r[k][0] = 3.0;  // the collision
  MetricsContext ctx = testContext();
  ctx.spike_ticks = 2;  // the spike goes, the pulse and the collision count from their 2nd tick
  MetricList m = computeMetrics(run, ctx);
  EXPECT_EQ(metric(m, "detection_time_s"), run.t[21]);
  EXPECT_EQ(metric(m, "false_alarm_count"), 1.0);
  EXPECT_DOUBLE_EQ(metric(m, "false_alarm_tick_fraction"), 2.0 / 228.0);  // ticks 21, 22
  EXPECT_DOUBLE_EQ(metric(m, "contact_detection_delay_s"), run.t[105] - run.t[100]);
  // Per-tick thresholds: 4 N·m on joint 1 over ticks 0..60 hide the pulse and
  // the spike; the constant ones of the context are then not used.
  ctx = testContext();
  run.r_low.assign(300, ctx.r_low_Nm);
  for (std::size_t k = 0; k <= 60; ++k) run.r_low[k][0] = 4.0;
  ctx.r_low_Nm.setConstant(std::numeric_limits<double>::quiet_NaN());
  m = computeMetrics(run, ctx);
  EXPECT_EQ(metric(m, "detection_time_s"), run.t[104]);
  EXPECT_EQ(metric(m, "false_alarm_count"), 0.0);
  EXPECT_DOUBLE_EQ(metric(m, "contact_detection_delay_s"), run.t[104] - run.t[100]);
}

TEST(Metrics, EmptyRunIsNaNExceptCounts) {
  const MetricList m = computeMetrics(RunResult{}, testContext());
  for (const auto& [name, value] : m) {
    if (name == "num_impacts" || name == "links_hit_mask" || name == "saturated_ticks" || name == "false_alarm_count")
      EXPECT_EQ(value, 0.0) << name;
    else
      EXPECT_TRUE(std::isnan(value)) << name;
  }
  EXPECT_TRUE(contactEpisodes(RunResult{}, 0.005).empty());
  EXPECT_EQ(linksHitString(RunResult{}), "");
}

TEST(Metrics, MissingSeriesGiveNaN) {
  RunResult run = quietRun(10);
  run.r.clear();
  run.penetration.clear();
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_TRUE(std::isnan(metric(m, "max_abs_residual_Nm")));
  EXPECT_TRUE(std::isnan(metric(m, "detection_time_s")));
  EXPECT_TRUE(std::isnan(metric(m, "num_impacts")));
  EXPECT_TRUE(std::isnan(metric(m, "first_contact_s")));
}

TEST(Metrics, NaNInASeriesPropagatesToItsMaximum) {
  RunResult run = quietRun(10);
  run.tau[3][2] = std::nan("");
  run.tau[4][2] = 50.0;
  EXPECT_TRUE(std::isnan(metric(computeMetrics(run, testContext()), "max_abs_torque_Nm")));
}

// The names of docs/schema.md (a contract: the HDF5 summary and users'
// scripts read them), all present, each once.
TEST(Metrics, EverySection7NameIsPresentOnce) {
  const std::vector<std::string> contract = {
      "peak_contact_force_N",      "impact_speed_m_per_s",        "impact_speed_normal_m_per_s",
      "first_contact_s",           "num_impacts",                 "links_hit_mask",
      "detection_delay_s",         "relax_time_s",                "abort_time_s",
      "rest_time_s",               "max_position_error_m",        "final_position_error_m",
      "max_orientation_error_rad", "final_orientation_error_rad", "max_abs_residual_Nm",
      "max_abs_torque_Nm",         "saturated_ticks",             "max_joint_speed_ratio",
      "max_joint_position_ratio",  "task_completed"};
  const MetricList m = computeMetrics(quietRun(5), testContext());
  for (const std::string& name : contract) {
    const auto count = std::count_if(m.begin(), m.end(), [&](const auto& p) { return p.first == name; });
    EXPECT_EQ(count, 1) << name;
  }
  EXPECT_TRUE(std::isnan(metricValue(m, "no_such_metric")));
  EXPECT_EQ(metricValue(m, "num_impacts"), 0.0);
}

}  // namespace
}  // namespace lwr
