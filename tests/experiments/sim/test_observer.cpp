// The momentum observer in the simulated plant: r ≈ 0 in free motion, and
// the first-order step response of eq. (8) to an unmodelled constant joint
// torque, for each discrete form, checked against a re-computation from the
// recorded data and against the continuous response.
#include <gtest/gtest.h>

#include <cmath>

#include "experiments/sim/simulator.h"
#include "model/coriolis.h"
#include "model/crba.h"
#include "model/gravity.h"
#include "model/jacobian.h"
#include "model/kinematics.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

Scenario freeScenario() {
  Scenario sc;
  sc.obstacle.enabled = false;
  sc.strategy.kind = "none";
  return sc;
}

// β_k = Cᵀq̇ − g at the recorded states (controller's model = plant's).
std::vector<Vec7> betaOf(const RunResult& r) {
  const Model model = buildModel(test::defaultParams());
  Data d;
  std::vector<Vec7> beta;
  for (std::size_t k = 0; k < r.numTicks(); ++k)
    beta.push_back(coriolisTransposeTimesVelocity(model, d, r.q[k], r.qd[k]) - computeGravity(model, d, r.q[k]));
  return beta;
}

TEST(Observer, FreeMotionResidualTrapezoid) {
  const Scenario sc = freeScenario();
  const RunResult r = simulateRun(sc, test::defaultParams(), test::defaultParams());
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  Vec7 worst = Vec7::Zero();
  for (const Vec7& rk : r.r) worst = worst.cwiseMax(rk.cwiseAbs());
  std::printf("free motion, trapezoid: max |r_j| / r_low,j = %.2e\n", worst.cwiseQuotient(sc.monitor.r_low).maxCoeff());
  for (int j = 0; j < kNumJoints; ++j) EXPECT_LT(worst[j], 0.01 * sc.monitor.r_low[j]) << "joint " << j + 1;
}

TEST(Observer, FreeMotionResidualRectangleWithinItsBias) {
  Scenario sc = freeScenario();
  sc.observer.quadrature = "rectangle";
  const RunResult r = simulateRun(sc, test::defaultParams(), test::defaultParams());
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const std::vector<Vec7> beta = betaOf(r);
  const double dt = sc.controlPeriod();
  Vec7 beta_rate = Vec7::Zero(), worst = Vec7::Zero();
  for (std::size_t k = 1; k < beta.size(); ++k) beta_rate = beta_rate.cwiseMax(((beta[k] - beta[k - 1]) / dt).cwiseAbs());
  for (const Vec7& rk : r.r) worst = worst.cwiseMax(rk.cwiseAbs());
  for (int j = 0; j < kNumJoints; ++j) EXPECT_LE(worst[j], dt / 2 * beta_rate[j] + 1e-6) << "joint " << j + 1;
  EXPECT_GT(worst.maxCoeff(), 1e-4) << "the rectangle rule's bias must be visible";
}

struct StepCase {
  const char* filter;
  double continuous_tolerance;  // of |d|
};

class ObserverStep : public ::testing::TestWithParam<StepCase> {};

TEST_P(ObserverStep, FirstOrderResponseToAConstantJointTorque) {
  Scenario sc = freeScenario();
  sc.observer.filter = GetParam().filter;
  sc.observer.K_I << 60, 80, 100, 120, 140, 160, 180;
  sc.trajectory.rest_before = 0.4;
  sc.disturbance.torque << 0, 5.0, 0, -3.0, 0, 0, 0;  // joints 2 and 4
  sc.disturbance.start = 0.05;                           // a tick
  const RunResult r = simulateRun(sc, test::defaultParams(), test::defaultParams());
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const double dt = sc.controlPeriod();
  const Vec7 d = sc.disturbance.torque;

  // (i) The recorded r is the implemented discrete form applied to τ̂_k
  // recomputed here from the recorded q, q̇ and applied τ.
  const Model model = buildModel(test::defaultParams());
  Data data;
  const std::vector<Vec7> beta = betaOf(r);
  Vec7 r_re = Vec7::Zero();
  double worst_re = 0.0, scale = 0.0;
  for (std::size_t k = 1; k < r.numTicks(); ++k) {
    const Vec7 p = crba(model, data, r.q[k]) * r.qd[k];
    const Vec7 p_prev = crba(model, data, r.q[k - 1]) * r.qd[k - 1];
    const Vec7 tau_hat = (p - p_prev - dt * r.tau[k - 1] - 0.5 * dt * (beta[k - 1] + beta[k])) / dt;
    for (int j = 0; j < kNumJoints; ++j) {
      const double a = sc.observer.K_I[j] * dt;
      const std::string f = sc.observer.filter;
      r_re[j] = f == "explicit"   ? r_re[j] + a * (tau_hat[j] - r_re[j])
                : f == "implicit" ? (r_re[j] + a * tau_hat[j]) / (1 + a)
                                  : std::exp(-a) * r_re[j] + (1 - std::exp(-a)) * tau_hat[j];
    }
    worst_re = std::max(worst_re, (r.r[k] - r_re).cwiseAbs().maxCoeff());
    scale = std::max(scale, r_re.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst_re, 1e-9 * scale);

  // (ii) The continuous response d (1 − e^{−K_I (t − t0)}) of eq. (8).
  double worst = 0.0;
  for (std::size_t k = 0; k < r.numTicks() && r.t[k] < sc.trajectory.rest_before; ++k) {
    for (int j = 0; j < kNumJoints; ++j) {
      const double s = r.t[k] - sc.disturbance.start;
      const double expected = s > 0 ? d[j] * (1 - std::exp(-sc.observer.K_I[j] * s)) : 0.0;
      worst = std::max(worst, std::abs(r.r[k][j] - expected));
    }
  }
  std::printf("%s: largest deviation from the continuous step response %.3e of |d|max\n", sc.observer.filter.c_str(),
              worst / d.cwiseAbs().maxCoeff());
  EXPECT_LE(worst, GetParam().continuous_tolerance * d.cwiseAbs().maxCoeff());
}

INSTANTIATE_TEST_SUITE_P(Forms, ObserverStep,
                         ::testing::Values(StepCase{"explicit", 0.025}, StepCase{"implicit", 0.025},
                                           StepCase{"exact", 0.001}),
                         [](const ::testing::TestParamInfo<StepCase>& i) { return std::string(i.param.filter); });

// A constant world-frame force at a point of link 4: τ_K = J_pᵀ F changes as
// the arm moves; r is the exact first-order filter of it (eq. 8).
TEST(Observer, TracksTheTorqueOfAConstantForceOnLink4) {
  Scenario sc = freeScenario();
  sc.disturbance.link = 4;
  sc.disturbance.force = Vec3(0.0, 15.0, -10.0);
  sc.disturbance.point = Vec3(0.0, 0.0, 0.1);  // on the forearm's axis, 0.1 m from the elbow
  sc.disturbance.start = 0.2;
  const RunResult r = simulateRun(sc, test::defaultParams(), test::defaultParams());
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const Model model = buildModel(test::defaultParams());
  Data data;
  std::vector<Vec7> tauK;
  for (std::size_t k = 0; k < r.numTicks(); ++k) {
    forwardKinematics(model, data, r.q[k]);
    const Pose link4 = linkPose(model, data, 3);
    tauK.push_back(r.t[k] >= sc.disturbance.start
                       ? Vec7(linkPointJacobian(data, 3, link4.p + link4.R * sc.disturbance.point).transpose() *
                              sc.disturbance.force)
                       : Vec7::Zero());
  }
  const double dt = sc.controlPeriod();
  Vec7 filtered = Vec7::Zero(), peak = Vec7::Zero();
  double worst = 0.0;
  for (std::size_t k = 1; k < r.numTicks(); ++k) {
    // τ_K over [t_{k−1}, t_k) by the trapezoid; the force starts at a tick.
    const Vec7 mean = r.t[k - 1] >= sc.disturbance.start ? Vec7(0.5 * (tauK[k - 1] + tauK[k])) : Vec7::Zero();
    for (int j = 0; j < kNumJoints; ++j) {
      const double decay = std::exp(-sc.observer.K_I[j] * dt);
      filtered[j] = decay * filtered[j] + (1 - decay) * mean[j];
    }
    worst = std::max(worst, (r.r[k] - filtered).cwiseAbs().maxCoeff());
    peak = peak.cwiseMax(tauK[k].cwiseAbs());
  }
  std::printf("force on link 4: max |r − filtered τ_K| = %.3e N*m (max |τ_K| %.2f N*m)\n", worst, peak.maxCoeff());
  EXPECT_GT(peak.maxCoeff(), 1.0);
  EXPECT_LE(worst, 0.01 * peak.maxCoeff());
}

// A scripted self-motion torque of 20 N·m in the dynamically consistent null
// space barely moves the end effector: only through the zero-order hold, so
// the change of the task error is O(Δt). With I − J#J it is not.
double excitationEffect(double rate_Hz, const char* projector) {
  Scenario sc = freeScenario();
  sc.control.saturation = false;
  sc.control.rate = rate_Hz;
  sc.strategy.null_projector = projector;
  const RunResult quiet = simulateRun(sc, test::defaultParams(), test::defaultParams());
  sc.strategy.excitation = 20.0;
  const RunResult excited = simulateRun(sc, test::defaultParams(), test::defaultParams());
  EXPECT_TRUE(excited.status.ok()) << excited.status.text();
  double worst = 0.0;
  for (std::size_t k = 0; k < quiet.numTicks(); ++k) {
    Vec6 d;
    d << excited.e_pos[k] - quiet.e_pos[k], excited.e_ori[k] - quiet.e_ori[k];
    worst = std::max(worst, d.cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(Observer, NullSpaceExcitationLeavesTheTaskAlone) {
  const double e1 = excitationEffect(1000.0, "dynamic"), e2 = excitationEffect(2000.0, "dynamic");
  const double pinv = excitationEffect(1000.0, "pinv");
  std::printf("task error change by a 20 N*m null-space excitation: dynamic %.3e (1 kHz), %.3e (2 kHz); pinv %.3e\n",
              e1, e2, pinv);
  EXPECT_LE(e1, 1.0 * 1e-3);  // c·Δt with c = 1 (m or rad)/s
  EXPECT_LE(e2, 0.5 * e1);
  EXPECT_GT(pinv, 10.0 * e1);
}

// A step external torque of size A on joint 4 against its threshold ε with
// the exact filter: r = A (1 − e^{−K_I t}) crosses ε at −ln(1 − ε/A)/K_I;
// the detection (a tick) is at most one tick later.
TEST(Observer, DetectionDelayOfAStep) {
  for (double A : {1.5, 3.0, 10.0}) {
    Scenario sc = freeScenario();
    sc.disturbance.torque.setZero();
    sc.disturbance.torque[3] = A;
    sc.disturbance.start = 0.05;
    sc.trajectory.rest_before = 0.2;
    const RunResult r = simulateRun(sc, test::defaultParams(), test::defaultParams());
    ASSERT_TRUE(r.status.ok()) << r.status.text();
    const double eps = sc.monitor.r_low[3], K = sc.observer.K_I[3];
    const double predicted = -std::log(1 - eps / A) / K;
    std::size_t k = 0;
    while (k < r.numTicks() && std::abs(r.r[k][3]) <= eps) ++k;
    ASSERT_LT(k, r.numTicks());
    const double delay = r.t[k] - sc.disturbance.start;
    std::printf("step %.1f N*m: detected after %.4f s, predicted %.4f s\n", A, delay, predicted);
    EXPECT_GE(delay, predicted - 1e-9);
    EXPECT_LE(delay, predicted + sc.controlPeriod() + 1e-9);
  }
}

TEST(Observer, RejectsUnstableExplicitGain) {
  Scenario sc = freeScenario();
  sc.observer.filter = "explicit";
  sc.observer.K_I.setConstant(2500.0);  // K_I Δt = 2.5
  EXPECT_THROW(simulateRun(sc, test::defaultParams(), test::defaultParams()), std::invalid_argument);
}

}  // namespace
}  // namespace lwr
