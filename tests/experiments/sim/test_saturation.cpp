// Torque saturation, tick by tick, on a run that saturates (the paper's test 2):
// with control.saturation on, every recorded τ is clip(τ_cmd) at the model's
// limits and saturated_ticks counts the ticks with some clipped joint; with it
// off, τ = τ_cmd on every tick. The rule is kept in docs/design.md
// sec. 3. That the observer is fed the clipped τ is checked in
// test_observer.cpp (the residual equals the filter of the applied τ).
#include <gtest/gtest.h>

#include <algorithm>

#include "analysis/metrics.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"

namespace lwr {
namespace {

Scenario paperTest2(bool saturation) {
  Scenario sc = paperTests(Scenario{})[1];
  setOption(sc, "control.saturation", saturation ? "true" : "false");
  return sc;
}

TEST(Saturation, EveryTickIsTheClippedCommandAndIsCounted) {
  const Scenario sc = paperTest2(true);
  const Vec7 tau_max = loadScenarioModel(sc).tau_max_Nm;
  const RunResult run = runScenario(sc);
  ASSERT_EQ(run.tau.size(), run.numTicks());
  ASSERT_EQ(run.tau_cmd.size(), run.numTicks());
  ASSERT_GT(run.numTicks(), 1000u);
  long clipped_ticks = 0;
  for (std::size_t k = 0; k < run.numTicks(); ++k) {
    bool clipped = false;
    for (int j = 0; j < kNumJoints; ++j) {
      const double cmd = run.tau_cmd[k][j];
      const double expected = std::clamp(cmd, -tau_max[j], tau_max[j]);
      ASSERT_EQ(run.tau[k][j], expected) << "tick " << k << ", joint " << j + 1;
      ASSERT_LE(std::abs(run.tau[k][j]), tau_max[j]) << "tick " << k << ", joint " << j + 1;
      clipped = clipped || expected != cmd;
    }
    clipped_ticks += clipped;
  }
  EXPECT_GT(clipped_ticks, 0) << "test 2 must saturate for this test to mean anything";
  EXPECT_EQ(metricValue(run.metrics, "saturated_ticks"), static_cast<double>(clipped_ticks));
}

TEST(Saturation, OffMeansTheCommandIsApplied) {
  const Scenario sc = paperTest2(false);
  const Vec7 tau_max = loadScenarioModel(sc).tau_max_Nm;
  const RunResult run = runScenario(sc);
  ASSERT_EQ(run.tau.size(), run.numTicks());
  ASSERT_GT(run.numTicks(), 1000u);
  long beyond = 0;
  for (std::size_t k = 0; k < run.numTicks(); ++k) {
    ASSERT_EQ(run.tau[k], run.tau_cmd[k]) << "tick " << k;
    beyond += (run.tau_cmd[k].cwiseAbs().array() > tau_max.array()).any();
  }
  EXPECT_GT(beyond, 0) << "without saturation the command must exceed a limit somewhere";
  EXPECT_EQ(metricValue(run.metrics, "saturated_ticks"), static_cast<double>(beyond));
}

}  // namespace
}  // namespace lwr
