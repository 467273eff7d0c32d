// The monitor's thresholds in whole runs (docs/design.md sec. 5): at the
// defaults they are the constant r_low_scale r_low at every tick and CD is
// eq. (23) with them; with a 10 % mass error the free-motion residual trips
// the constant thresholds but not the dynamic ones with c = 0.1, which still
// detect the collision; spike rejection delays a detection by exactly
// spike_ticks − 1 ticks and changes nothing before it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "analysis/metrics.h"
#include "experiments/sim/runner.h"
#include "strategies/collision_monitor.h"

namespace lwr {
namespace {

double metric(const RunResult& run, const std::string& name) { return metricValue(run.metrics, name); }

// The three paper tests at the defaults: the recorded r_low is r0 at every
// tick, CD is max_j |r_j| / r0_j bit for bit, and the mode is reacting (or
// beyond) exactly where CD > 1 first holds.
TEST(DynamicThresholds, DefaultsAreTheConstantThresholdsAtEveryTick) {
  for (const Scenario& sc : paperTests(Scenario{})) {
    const RunResult run = runScenario(sc);
    ASSERT_TRUE(run.status.ok()) << sc.name << ": " << run.status.text();
    const Vec7 r0 = detectionThresholds(sc.monitor);
    ASSERT_EQ(run.r_low.size(), run.numTicks()) << sc.name;
    std::size_t first_cd = run.numTicks(), first_mode = run.numTicks();
    for (std::size_t k = 0; k < run.numTicks(); ++k) {
      ASSERT_EQ(run.r_low[k], r0) << sc.name << " tick " << k;
      ASSERT_EQ(run.CD[k], run.r[k].cwiseAbs().cwiseQuotient(r0).maxCoeff()) << sc.name << " tick " << k;
      if (first_cd == run.numTicks() && run.CD[k] > 1.0) first_cd = k;
      if (first_mode == run.numTicks() && run.mode[k] != 0) first_mode = k;
    }
    ASSERT_LT(first_cd, run.numTicks()) << sc.name << ": the collision is detected";
    EXPECT_EQ(first_mode, first_cd) << sc.name;
    EXPECT_EQ(metric(run, "detection_time_s"), run.t[first_cd]) << sc.name;
  }
}

Scenario massError(bool obstacle, double c) {
  Scenario sc;
  sc.model.controller_mass_scale = 1.1;
  sc.strategy.kind = "none";
  sc.obstacle.enabled = obstacle;
  sc.monitor.r_low_tau = Vec7::Constant(c);
  return sc;
}

TEST(DynamicThresholds, TenPercentMassErrorNeedsCOfATenth) {
  const RunResult fixed = runScenario(massError(false, 0.0));
  ASSERT_TRUE(fixed.status.ok()) << fixed.status.text();
  // The constant thresholds: the gravity error alone (10 % of g) trips them at rest.
  EXPECT_LT(metric(fixed, "detection_time_s"), 0.1);
  EXPECT_GT(metric(fixed, "false_alarm_tick_fraction"), 0.5);

  const Scenario dyn_sc = massError(false, 0.1);
  const RunResult dyn = runScenario(dyn_sc);
  ASSERT_TRUE(dyn.status.ok()) << dyn.status.text();
  const Vec7 r0 = detectionThresholds(dyn_sc.monitor);
  double worst = 0.0;
  for (std::size_t k = 0; k < dyn.numTicks(); ++k) {
    // τ_model at tick k is the torque applied over the previous tick (0 before the first).
    const Vec7 tau_prev = k ? dyn.tau[k - 1] : Vec7::Zero();
    const Vec7 expected = r0 + 0.1 * tau_prev.cwiseAbs();
    for (int j = 0; j < kNumJoints; ++j)
      ASSERT_NEAR(dyn.r_low[k][j], expected[j], 1e-12 * expected[j]) << "tick " << k << " joint " << j + 1;
    worst = std::max(worst, dyn.r[k].cwiseAbs().cwiseQuotient(dyn.r_low[k]).maxCoeff());
  }
  std::printf("10 %% mass error, free motion: max |r_j| / r_low,j(t) = %.3f (c = 0.1)\n", worst);
  EXPECT_LT(worst, 0.9);  // margin: the c term bounds the link-only mismatch 0.1 (M q̈ + C q̇ + g)
  EXPECT_TRUE(std::isnan(metric(dyn, "detection_time_s")));
  EXPECT_EQ(metric(dyn, "false_alarm_tick_fraction"), 0.0);

  const RunResult hit = runScenario(massError(true, 0.1));
  ASSERT_TRUE(hit.status.ok()) << hit.status.text();
  const double contact = metric(hit, "first_contact_s");
  ASSERT_TRUE(std::isfinite(contact));
  std::printf("with the obstacle: first contact %.4f s, detected %.4f s later\n", contact,
              metric(hit, "contact_detection_delay_s"));
  EXPECT_GE(metric(hit, "detection_time_s"), contact);  // no false alarm before it
  EXPECT_LT(metric(hit, "contact_detection_delay_s"), 0.02);
  EXPECT_EQ(metric(hit, "false_alarm_count"), 0.0);
}

// spike_ticks m on the default nullspace run: the same run up to the tick k1
// the residual first crosses the threshold; there the m = 1 run reacts and
// the other does not yet; its detection comes m − 1 ticks later (the
// residual stays above the threshold), in the metrics as in the mode.
TEST(DynamicThresholds, SpikeTicksDelayTheDetectionByMMinusOneTicks) {
  const Scenario base;
  const RunResult one = runScenario(base);
  ASSERT_TRUE(one.status.ok()) << one.status.text();
  const double dt = base.controlPeriod();
  const long k1 = std::lround(metric(one, "detection_time_s") / dt);
  ASSERT_GT(k1, 0);
  const auto at = [](long k) { return static_cast<std::size_t>(k); };
  for (int m : {2, 4}) {
    Scenario sc = base;
    sc.monitor.spike_ticks = m;
    const RunResult run = runScenario(sc);
    ASSERT_TRUE(run.status.ok()) << run.status.text();
    const long km = std::lround(metric(run, "detection_time_s") / dt);
    EXPECT_EQ(km, k1 + m - 1) << "m = " << m;
    for (long k = 0; k <= k1; ++k) ASSERT_EQ(run.q[at(k)], one.q[at(k)]) << "m = " << m << " tick " << k;
    for (long k = 0; k < k1; ++k) ASSERT_EQ(run.tau[at(k)], one.tau[at(k)]) << "m = " << m << " tick " << k;
    EXPECT_NE(run.tau[at(k1)], one.tau[at(k1)]) << "m = " << m << ": only the m = 1 run reacts at k1";
    EXPECT_EQ(run.mode[at(km - 1)], 0) << "m = " << m;
    EXPECT_NE(run.mode[at(km)], 0) << "m = " << m;
  }
}

}  // namespace
}  // namespace lwr
