// Calibration and spike rejection in whole runs (docs/design.md sec. 5): the
// threshold inputs recomputed from a record are those the monitor used; the
// thresholds calibrated on one path keep a 10 % mass-error run free of false
// alarms on another path and still detect its collision; a calibrated run is
// the run with its fitted thresholds given explicitly, with the fit stored;
// the median filter in a run is the median of the unfiltered run's residuals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>

#include "analysis/metrics.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/threshold_calibration_run.h"
#include "strategies/collision_monitor.h"

namespace lwr {
namespace {

double metric(const RunResult& run, const std::string& name) { return metricValue(run.metrics, name); }

const AttributeValue* attribute(const RunResult& run, const std::string& name) {
  for (const auto& [k, v] : run.parameters)
    if (k == name) return &v;
  return nullptr;
}

Scenario massError() {
  Scenario sc;
  sc.model.controller_mass_scale = 1.1;
  sc.strategy.kind = "none";
  return sc;
}

TEST(ThresholdCalibrationRun, RecordedInputsAreTheMonitors) {
  Scenario sc = massError();
  sc.sensors.velocity_filter = 200.0;
  sc.sensors.tau_noise = 0.1;
  sc.monitor.r_low_qd = Vec7::Constant(0.05);
  sc.monitor.r_low_qdd = Vec7::Constant(0.01);
  sc.monitor.r_low_tau = Vec7::Constant(0.1);
  const RunResult run = runScenario(sc);
  ASSERT_TRUE(run.status.ok()) << run.status.text();
  ASSERT_FALSE(run.qd_meas.empty());
  const std::vector<ThresholdInputs> in = recordedThresholdInputs(run, sc, loadControllerModel(sc));
  ASSERT_EQ(in.size(), run.numTicks());
  for (std::size_t k = 0; k < run.numTicks(); ++k) {
    const Vec7 expected = dynamicThresholds(sc.monitor, in[k]);
    for (int j = 0; j < kNumJoints; ++j)
      ASSERT_NEAR(run.r_low[k][j], expected[j], 1e-9 * expected[j]) << "tick " << k << " joint " << j + 1;
  }
}

// Calibrated on the paper's line, judged on a shorter, faster one (0.7 m in 0.8 s).
TEST(ThresholdCalibrationRun, FitGeneralisesToAnotherPathAndStillDetects) {
  Scenario calib = massError();
  calib.monitor.calibration = "dynamic";
  const Calibration cal = calibrateThresholds(calib, loadScenarioModel(calib), loadControllerModel(calib));
  EXPECT_EQ(cal.fit.ticks, 1101u);
  EXPECT_EQ(cal.fit.safety, 2.0);  // the documented default
  std::printf("fit c (before the safety factor):");
  for (int j = 0; j < kNumJoints; ++j) std::printf(" %.4f", cal.fit.c[j]);
  std::printf("\n");
  Scenario other = massError();
  other.trajectory.length = 0.7;
  other.trajectory.duration = 0.8;
  other.monitor = cal.calibrated.monitor;
  other.monitor.calibration = "off";
  other.obstacle.enabled = false;
  const RunResult free = runScenario(other);
  ASSERT_TRUE(free.status.ok()) << free.status.text();
  double worst = 0.0;
  for (std::size_t k = 0; k < free.numTicks(); ++k)
    worst = std::max(worst, free.r[k].cwiseAbs().cwiseQuotient(free.r_low[k]).maxCoeff());
  std::printf("other path, free motion: max |r_j| / r_low,j(t) = %.3f\n", worst);
  EXPECT_LT(worst, 1.0);
  EXPECT_EQ(metric(free, "false_alarm_tick_fraction"), 0.0);
  // The constant thresholds see the same model error as a collision.
  Scenario fixed = other;
  fixed.monitor = MonitorConfig{};
  EXPECT_GT(metric(runScenario(fixed), "false_alarm_tick_fraction"), 0.5);

  other.obstacle.enabled = true;
  const RunResult hit = runScenario(other);
  ASSERT_TRUE(hit.status.ok()) << hit.status.text();
  const double contact = metric(hit, "first_contact_s");
  ASSERT_TRUE(std::isfinite(contact));
  std::printf("other path with the obstacle: contact %.4f s, detected %.4f s later\n", contact,
              metric(hit, "contact_detection_delay_s"));
  EXPECT_GE(metric(hit, "detection_time_s"), contact);
  EXPECT_LT(metric(hit, "contact_detection_delay_s"), 0.02);
}

// monitor.calibration dynamic: the run is the run with the fitted thresholds
// given (bit for bit), its attributes hold them and the fit.
TEST(ThresholdCalibrationRun, CalibratedRunIsTheRunWithItsThresholds) {
  Scenario sc = massError();
  sc.monitor.calibration = "dynamic";
  const RunResult run = runScenario(sc);
  ASSERT_TRUE(run.status.ok()) << run.status.text();
  const Calibration cal = calibrateThresholds(sc, loadScenarioModel(sc), loadControllerModel(sc));
  Scenario given = cal.calibrated;
  given.monitor.calibration = "off";
  const RunResult same = runScenario(given);
  ASSERT_EQ(run.numTicks(), same.numTicks());
  for (std::size_t k = 0; k < run.numTicks(); ++k) {
    ASSERT_EQ(run.r_low[k], same.r_low[k]) << k;
    ASSERT_EQ(run.tau[k], same.tau[k]) << k;
  }
  EXPECT_EQ(metric(run, "detection_time_s"), metric(same, "detection_time_s"));
  const auto* r_low = std::get_if<std::vector<double>>(attribute(run, "monitor.r_low"));
  const auto* r0 = std::get_if<std::vector<double>>(attribute(run, "calibration.r0"));
  const auto* safety = std::get_if<double>(attribute(run, "calibration.safety"));
  ASSERT_TRUE(r_low && r0 && safety);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ((*r_low)[j], *safety * (*r0)[j]);
  for (const char* name : {"calibration.a", "calibration.b", "calibration.c", "calibration.rms_residual",
                           "calibration.shift", "calibration.max_abs_r", "calibration.ticks"})
    EXPECT_NE(attribute(run, name), nullptr) << name;
  EXPECT_EQ(attribute(same, "calibration.r0"), nullptr);
}

// Strategy none: the motion does not depend on the monitor, so the median's
// detection must be that of the median of the m = 1 run's residuals (zeros
// before the first tick).
TEST(ThresholdCalibrationRun, MedianInARunIsTheMedianOfTheResiduals) {
  Scenario base;
  base.strategy.kind = "none";
  base.sensors.tau_noise = 0.3;
  const RunResult one = runScenario(base);
  ASSERT_TRUE(one.status.ok());
  for (int m : {3, 5}) {
    Scenario sc = base;
    sc.monitor.spike_filter = "median";
    sc.monitor.spike_ticks = m;
    const RunResult run = runScenario(sc);
    ASSERT_EQ(run.r, one.r);
    long expected = -1;
    for (std::size_t k = 0; k < one.numTicks() && expected < 0; ++k)
      for (int j = 0; j < kNumJoints; ++j) {
        std::vector<double> w;
        for (int i = 0; i < m; ++i) w.push_back(k >= static_cast<std::size_t>(i) ? one.r[k - i][j] : 0.0);
        std::sort(w.begin(), w.end());
        if (std::abs(w[static_cast<std::size_t>(m / 2)]) > one.r_low[k][j]) expected = static_cast<long>(k);
      }
    ASSERT_GE(expected, 0);
    EXPECT_EQ(metric(run, "detection_time_s"), one.t[static_cast<std::size_t>(expected)]) << "m = " << m;
    std::printf("tau noise 0.3 N*m: detection %.4f s with m = 1, %.4f s with the median of %d\n",
                metric(one, "detection_time_s"), metric(run, "detection_time_s"), m);
  }
}

}  // namespace
}  // namespace lwr
