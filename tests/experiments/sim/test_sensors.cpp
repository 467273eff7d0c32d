// Simulated sensing: quantisation onto the encoder grid, the velocity
// filter's ramp response against its transfer function, and seeded noise
// (off: bit-identical to ideal sensing; same seed: same run; other seed: not).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "experiments/sim/runner.h"
#include "experiments/sim/sensors.h"

namespace lwr {
namespace {

TEST(Sensors, QuantisedAnglesLieOnTheEncoderGrid) {
  std::mt19937_64 rng(3);
  for (int bits : {8, 14, 20}) {
    const double step = 2 * M_PI / std::ldexp(1.0, bits);
    for (int n = 0; n < 1000; ++n) {
      const double q = std::uniform_real_distribution<double>(-3.0, 3.0)(rng);
      const double m = quantizeAngle(q, bits);
      EXPECT_NEAR(m / step, std::round(m / step), 1e-9) << bits;
      EXPECT_LE(std::abs(m - q), 0.5 * step * (1 + 1e-12)) << bits;
    }
  }
  EXPECT_EQ(quantizeAngle(0.123, 0), 0.123);  // 0 bits: ideal
}

// q = s t sampled every Δt: the filter's output is s (1 − a^k), its
// transfer function's step response to the constant difference s.
TEST(Sensors, VelocityFilterRampResponse) {
  const double dt = 1e-3, s = 0.7, fc = 40.0;
  VelocityFilter f(fc, dt);
  const double a = std::exp(-2 * M_PI * fc * dt);
  EXPECT_DOUBLE_EQ(f.pole(), a);
  for (int k = 0; k < 200; ++k) {
    const Vec7 v = f.update(Vec7::Constant(s * k * dt));
    const double expected = s * (1 - std::pow(a, k));
    EXPECT_NEAR(v[3], expected, 1e-9 * s) << "tick " << k;
  }
}

Scenario quick() {
  Scenario sc;
  sc.trajectory.duration = 0.4;
  sc.trajectory.length = 0.3;
  sc.trajectory.rest_after = 0.05;
  return sc;
}

bool sameRun(const RunResult& a, const RunResult& b) {
  if (a.numTicks() != b.numTicks()) return false;
  for (std::size_t k = 0; k < a.numTicks(); ++k)
    if (a.q[k] != b.q[k] || a.tau[k] != b.tau[k] || a.r[k] != b.r[k]) return false;
  return true;
}

TEST(Sensors, SeededNoise) {
  const RunResult ideal = runScenario(quick());
  Scenario seeded = quick();
  seeded.sensors.seed = 42;  // no noise: the seed changes nothing
  EXPECT_TRUE(sameRun(ideal, runScenario(seeded)));
  EXPECT_TRUE(ideal.q_meas.empty());

  Scenario noisy = quick();
  noisy.sensors.q_noise = 1e-5;
  noisy.sensors.tau_noise = 0.05;
  noisy.sensors.velocity_filter = 100.0;
  noisy.sensors.encoder_bits = 20;
  const RunResult a = runScenario(noisy), b = runScenario(noisy);
  ASSERT_TRUE(a.status.ok()) << a.status.text();
  EXPECT_TRUE(sameRun(a, b));
  EXPECT_FALSE(sameRun(a, ideal));
  noisy.sensors.seed = 2;
  EXPECT_FALSE(sameRun(a, runScenario(noisy)));
  // Measured q is recorded and lies on the encoder grid.
  ASSERT_EQ(a.q_meas.size(), a.numTicks());
  const double step = 2 * M_PI / std::ldexp(1.0, 20);
  for (const Vec7& q : a.q_meas)
    for (int j = 0; j < kNumJoints; ++j) ASSERT_NEAR(q[j] / step, std::round(q[j] / step), 1e-6);
  // The noise shows in the free-motion residual.
  double worst = 0.0;
  for (std::size_t k = 0; k < a.numTicks() && a.t[k] < 0.09; ++k) worst = std::max(worst, a.r[k].cwiseAbs().maxCoeff());
  EXPECT_GT(worst, 1e-3);
}

// monitor.r_low_scale is the same as scaling r_low: the runs are bit-identical
// (and the scale really reaches the monitor: a large scale delays detection).
TEST(Sensors, ThresholdScaleEqualsScaledThresholds) {
  Scenario scaled = quick();
  scaled.strategy.kind = "nullspace";  // detection changes the commanded torque
  scaled.sensors.tau_noise = 0.3;
  scaled.monitor.r_low_scale = 0.25;
  Scenario explicit_low = scaled;
  explicit_low.monitor.r_low_scale = 1.0;
  explicit_low.monitor.r_low = 0.25 * scaled.monitor.r_low;
  const RunResult a = runScenario(scaled), b = runScenario(explicit_low);
  ASSERT_TRUE(a.status.ok()) << a.status.text();
  EXPECT_TRUE(sameRun(a, b));
  auto metric = [](const RunResult& r, const std::string& name) {
    for (const auto& [n, v] : r.metrics)
      if (n == name) return v;
    return std::nan("");
  };
  EXPECT_EQ(metric(a, "false_alarm_count"), metric(b, "false_alarm_count"));
  Scenario unscaled = scaled;
  unscaled.monitor.r_low_scale = 1.0;
  EXPECT_FALSE(sameRun(a, runScenario(unscaled)));
}

}  // namespace
}  // namespace lwr
