// Model error: the controller and observer run on their own parameter set.
// With the plant's set the run is bit-identical to the default one; with a
// 10 % mass error the free-motion residual is the model mismatch
// ΔM q̈ + ΔC q̇ + Δg, filtered by eq. (8), as computed here independently.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/metrics.h"
#include "experiments/sim/runner.h"
#include "model/joint_friction.h"
#include "model/rnea.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

Scenario freeMotion() {
  Scenario sc;
  sc.obstacle.enabled = false;
  sc.strategy.kind = "none";
  return sc;
}

TEST(ModelError, ControllerModelEqualToThePlantsIsBitIdentical) {
  const RunResult a = runScenario(freeMotion());
  Scenario sc = freeMotion();
  sc.model.controller_file = defaultModelFile();
  const RunResult b = runScenario(sc);
  ASSERT_EQ(a.numTicks(), b.numTicks());
  for (std::size_t k = 0; k < a.numTicks(); ++k) {
    ASSERT_EQ(a.q[k], b.q[k]) << k;
    ASSERT_EQ(a.tau[k], b.tau[k]) << k;
    ASSERT_EQ(a.r[k], b.r[k]) << k;
  }
}

TEST(ModelError, TenPercentMassErrorGivesTheMismatchResidual) {
  Scenario sc = freeMotion();
  sc.model.controller_mass_scale = 1.1;
  const RunResult run = runScenario(sc);
  ASSERT_TRUE(run.status.ok()) << run.status.text();
  // ΔM q̈ + ΔC q̇ + Δg = 0.1 (M_link q̈ + C q̇ + g): the link-only inverse dynamics.
  LwrParameters link_only = loadScenarioModel(sc);
  link_only.rotor_inertia_kg_m2.setZero();
  const Model model = buildModel(link_only);
  Data d;
  const double dt = sc.controlPeriod();
  std::vector<Vec7> mismatch(run.numTicks(), Vec7::Zero());
  for (std::size_t k = 1; k + 1 < run.numTicks(); ++k) {
    const Vec7 qdd = (run.qd[k + 1] - run.qd[k - 1]) / (2 * dt);
    mismatch[k] = 0.1 * rnea(model, d, run.q[k], run.qd[k], qdd);
  }
  mismatch[0] = 0.1 * rnea(model, d, run.q[0], run.qd[0], Vec7::Zero());
  mismatch.back() = mismatch[run.numTicks() - 2];
  // Filter it as the observer does (exact form, trapezoid over each tick).
  Vec7 filtered = Vec7::Zero();
  double worst = 0.0, peak = 0.0, peak_r = 0.0;
  for (std::size_t k = 1; k + 1 < run.numTicks(); ++k) {
    const Vec7 mean = 0.5 * (mismatch[k - 1] + mismatch[k]);
    for (int j = 0; j < kNumJoints; ++j) {
      const double a = std::exp(-sc.observer.K_I[j] * dt);
      filtered[j] = a * filtered[j] + (1 - a) * mean[j];
    }
    // The gravity mismatch is there from t = 0, where the observer starts at r = 0.
    if (run.t[k] < 0.05) continue;
    worst = std::max(worst, (run.r[k] - filtered).cwiseAbs().maxCoeff());
    peak = std::max(peak, filtered.cwiseAbs().maxCoeff());
    peak_r = std::max(peak_r, run.r[k].cwiseAbs().maxCoeff());
  }
  std::printf("10 %% mass error: max |r| %.3f N*m, predicted %.3f N*m, largest difference %.3e N*m\n", peak_r, peak,
              worst);
  EXPECT_GT(peak_r, 1.0) << "the mismatch is visible";
  EXPECT_LE(worst, 0.02 * peak);
}

TEST(ModelError, InconsistentGazSetForTheControllerOnly) {
  Scenario sc = freeMotion();
  sc.model.controller_dynamics = "gaz2016_verbatim";
  const RunResult run = runScenario(sc);
  EXPECT_TRUE(run.status.ok()) << run.status.text();
  EXPECT_GT(metricValue(run.metrics, "max_abs_residual_Nm"), 1e-3);
  // The plant never takes that set: its loader refuses it without the flag.
  LoadOptions plant;
  plant.dynamics_set = "gaz2016_verbatim";
  EXPECT_THROW(loadLwrParameters(defaultModelFile(), plant), ParameterError);
}

// Joint friction in the plant is an external torque −f(q̇) to an observer
// that does not model it; with the observer's f hook set to the plant's
// friction, the residual returns to (nearly) zero.
TEST(ModelError, FrictionSeenByTheObserverAndCompensated) {
  Scenario sc = freeMotion();
  sc.friction.viscous.setConstant(2.0);
  sc.friction.coulomb.setConstant(1.0);
  sc.friction.smoothing = 0.1;
  const RunResult bare = runScenario(sc);
  ASSERT_TRUE(bare.status.ok()) << bare.status.text();
  const FrictionConfig& f = sc.friction;
  const double dt = sc.controlPeriod();
  Vec7 filtered = Vec7::Zero();
  double worst = 0.0, peak = 0.0;
  for (std::size_t k = 1; k < bare.numTicks(); ++k) {
    const Vec7 mean = -0.5 * (frictionTorque(f, bare.qd[k - 1]) + frictionTorque(f, bare.qd[k]));
    for (int j = 0; j < kNumJoints; ++j) {
      const double a = std::exp(-sc.observer.K_I[j] * dt);
      filtered[j] = a * filtered[j] + (1 - a) * mean[j];
    }
    worst = std::max(worst, (bare.r[k] - filtered).cwiseAbs().maxCoeff());
    peak = std::max(peak, filtered.cwiseAbs().maxCoeff());
  }
  sc.observer.friction_scale = 1.0;
  const RunResult compensated = runScenario(sc);
  double comp = 0.0;
  for (const Vec7& r : compensated.r) comp = std::max(comp, r.cwiseAbs().maxCoeff());
  std::printf("friction: uncompensated max |r| %.3f N*m (vs filtered -f: %.2e); compensated %.2e N*m\n", peak, worst,
              comp);
  EXPECT_GT(peak, 1.0);
  EXPECT_LE(worst, 0.02 * peak);
  EXPECT_LE(comp, 0.02 * peak);
}

}  // namespace
}  // namespace lwr
