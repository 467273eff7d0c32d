// The paper's three tests on the default scene (lwr-sim with no arguments):
// the trends the paper reports (docs/design.md sec. 7), asserted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/metrics.h"
#include "experiments/sim/runner.h"
#include "model/gravity.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

class PaperTests : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runs = new std::vector<RunResult>();
    for (const Scenario& sc : paperTests(Scenario{})) runs->push_back(runScenario(sc));
  }
  static void TearDownTestSuite() { delete runs; }
  static double m(int test, const char* name) { return metricValue((*runs)[test - 1].metrics, name); }
  static const RunResult& run(int test) { return (*runs)[test - 1]; }
  static std::vector<RunResult>* runs;
};
std::vector<RunResult>* PaperTests::runs = nullptr;

TEST_F(PaperTests, AllRunsSucceed) {
  for (int i = 1; i <= 3; ++i) EXPECT_TRUE(run(i).status.ok()) << run(i).status.text() << " test " << i;
}

// Test 1 is the paper's relax without thresholds, run as nullspace: the same
// run bit for bit, every recorded series and event (eq. 26 reduces to eq. 24).
TEST_F(PaperTests, Test1AsNullspaceIsRelaxWithoutThresholds) {
  Scenario relax = paperTests(Scenario{})[0];
  EXPECT_EQ(relax.strategy.kind, "nullspace");
  relax.strategy.kind = "relax";
  const RunResult r = runScenario(relax);
  const RunResult& n = run(1);
#define LWR_EXPECT_SAME_SERIES(name, ...) EXPECT_TRUE(r.name == n.name) << #name " differs";
  LWR_RUN_RECORD_FIELDS(LWR_EXPECT_SAME_SERIES)
#undef LWR_EXPECT_SAME_SERIES
  ASSERT_EQ(r.events.size(), n.events.size());
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    EXPECT_EQ(r.events[i].t_s, n.events[i].t_s);
    EXPECT_EQ(r.events[i].kind, n.events[i].kind);
    EXPECT_EQ(r.events[i].value, n.events[i].value);
  }
}

TEST_F(PaperTests, Test1FirstImpactOnLink4AndTaskCompleted) {
  const RunResult& r = run(1);
  std::size_t k = 0;
  while (k < r.numTicks() && r.penetration[k].maxCoeff() <= 0.0) ++k;
  ASSERT_LT(k, r.numTicks()) << "no contact";
  EXPECT_GE(r.t[k], 0.25);
  EXPECT_LE(r.t[k], 0.5);
  EXPECT_GT(r.penetration[k][3], 0.0) << "link 4 touches first";
  EXPECT_EQ((r.penetration[k].array() > 0.0).count(), 1) << "link 4 alone";
  EXPECT_EQ(m(1, "task_completed"), 1.0);
  EXPECT_LT(m(1, "final_position_error_m"), 1e-3);
  EXPECT_LT(m(1, "final_orientation_error_rad"), M_PI / 180);
}

// A scene a real LWR4 could make: every joint within 95 % of its range,
// |q − mid| / half-range <= 0.95, in all three tests (computed here from the
// rows and the model's limits, not from the metric).
TEST_F(PaperTests, EveryJointStaysWithin95PercentOfItsRange) {
  const LwrParameters p = loadScenarioModel(Scenario{});
  const Vec7 mid = 0.5 * (p.q_max_rad + p.q_min_rad), half = 0.5 * (p.q_max_rad - p.q_min_rad);
  for (int i = 1; i <= 3; ++i) {
    double worst = 0.0;
    for (const Vec7& q : run(i).q) worst = std::max(worst, (q - mid).cwiseAbs().cwiseQuotient(half).maxCoeff());
    EXPECT_LE(worst, 0.95) << "test " << i;
    EXPECT_GT(worst, 0.0) << "test " << i;
  }
}

TEST_F(PaperTests, Test1Sanity) {
  EXPECT_GE(m(1, "peak_contact_force_N"), 20.0);
  EXPECT_LE(m(1, "peak_contact_force_N"), 200.0);
  EXPECT_GE(m(1, "num_impacts"), 2.0);
}

TEST_F(PaperTests, Test2RelaxesBeforeTest1sPeakAndTurnsMore) {
  EXPECT_LT(m(2, "relax_time_s"), m(1, "peak_contact_time_s"));
  EXPECT_GE(m(2, "max_orientation_error_rad"), 3.0 * m(1, "max_orientation_error_rad"));
}

// Relaxing the orientation cuts the peak force and the position error, and
// the orientation error is recovered by the end.
TEST_F(PaperTests, Test2CutsForceAndPositionErrorAndRecovers) {
  EXPECT_LE(m(2, "peak_contact_force_N"), 0.8 * m(1, "peak_contact_force_N"));
  EXPECT_LE(m(2, "max_position_error_m"), 0.6 * m(1, "max_position_error_m"));
  EXPECT_LT(m(2, "final_orientation_error_rad"), M_PI / 180) << "orientation recovered by the end";
}

TEST_F(PaperTests, Test3EqualsTest2UntilTheAbortThenRestsHoldingGravity) {
  const RunResult &r2 = run(2), &r3 = run(3);
  const double t_abort = m(3, "abort_time_s");
  ASSERT_FALSE(std::isnan(t_abort)) << "the abort happens";
  std::size_t k = 0;
  for (; k < r3.numTicks() && r3.t[k] < t_abort; ++k) {
    ASSERT_EQ(r3.q[k], r2.q[k]) << "tick " << k;  // bit-identical before the abort tick
    ASSERT_EQ(r3.tau[k], r2.tau[k]) << "tick " << k;
    ASSERT_EQ(r3.r[k], r2.r[k]) << "tick " << k;
  }
  EXPECT_GT(k, 0u);
  const double rest = m(3, "rest_time_s");
  ASSERT_FALSE(std::isnan(rest)) << "at rest before the end";
  EXPECT_LT(rest, r3.t.back());
  // At rest the arm holds τ = g(q) (the residual has decayed: no contact).
  const Model model = buildModel(loadScenarioModel(Scenario{}));
  Data d;
  const Vec7 g = computeGravity(model, d, r3.q.back());
  EXPECT_TRUE(test::nearNormwise(r3.tau.back(), g, 0.01)) << "tau " << r3.tau.back().transpose();
}

// The residual against the contact model's ground truth: integrating
// ṙ = K_I (τ_K − r) (eq. 8) on the recorded τ_K reproduces the recorded r.
TEST_F(PaperTests, ResidualTracksTheContactTorque) {
  for (int i = 1; i <= 3; ++i) {
    const RunResult& r = run(i);
    const Scenario sc = paperTests(Scenario{})[i - 1];
    const double dt = sc.controlPeriod();
    Vec7 filt = Vec7::Zero();
    double worst = 0.0, peak = 0.0;
    for (std::size_t k = 1; k < r.numTicks(); ++k) {
      const Vec7 mean = 0.5 * (r.tau_ext[k - 1] + r.tau_ext[k]);
      for (int j = 0; j < kNumJoints; ++j) {
        const double a = std::exp(-sc.observer.K_I[j] * dt);
        filt[j] = a * filt[j] + (1 - a) * mean[j];
      }
      worst = std::max(worst, (r.r[k] - filt).cwiseAbs().maxCoeff());
      peak = std::max(peak, r.tau_ext[k].cwiseAbs().maxCoeff());
    }
    std::printf("test %d: max |r − filtered τ_K| = %.3f N*m, max |τ_K| = %.1f N*m\n", i, worst, peak);
    EXPECT_LE(worst, 0.1 * peak) << "test " << i;
  }
}

}  // namespace
}  // namespace lwr
