// The null-space projectors and the strategies' torques against Simbody's
// dynamics of the same arm (independent of the Eigen kernels the controller
// uses): dynamic consistency (eqs. 17-19), the closed loop of eq. (22), and
// the torque laws of eqs. (9), (24), (26).
#include <gtest/gtest.h>

#include "model/simbody_plant.h"
// Eigen side after Simbody (docs/design.md sec. 9.3).
#include <Eigen/Eigenvalues>

#include "model/all_terms.h"
#include "model/task_pose.h"
#include "strategies/null_space.h"
#include "strategies/strategy.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

// The strategy section with `kind` set (its gains as given, default: the table's).
StrategyConfig kindOf(const char* kind, StrategyConfig config = {}) {
  config.kind = kind;
  return config;
}

// Simbody's view of one state: q̈ under τ, and the analytical task Jacobian and
// bias built from Simbody's frame Jacobian of the flange.
class SimbodyArm {
 public:
  SimbodyArm() : plant_(test::defaultParams()) { state_ = plant_.initialize(); }

  void set(const Vec7& q, const Vec7& qd) {
    q_ = q;
    qd_ = qd;
    plant_.setJointState(state_, q, qd);
    plant_.system().realize(state_, SimTK::Stage::Velocity);
  }
  Vec7 accelerations(const Vec7& tau) {
    plant_.setJointTorques(state_, tau);
    plant_.system().realize(state_, SimTK::Stage::Acceleration);
    Vec7 a;
    for (int k = 0; k < kNumJoints; ++k) a[k] = plant_.link(k).getOneUDot(state_, 0);
    return a;
  }
  // Geometric Jacobian [linear; angular] and bias of the flange from Simbody.
  void flange(Mat6x7& J, Vec6& bias, Mat3& R) const {
    SimTK::Matrix JF;
    plant_.matter().calcFrameJacobian(state_, plant_.linkIndex(6), plant_.flangeInLink7(), JF);
    for (int k = 0; k < kNumJoints; ++k)
      for (int i = 0; i < 3; ++i) {
        J(i, k) = JF(3 + i, k);
        J(3 + i, k) = JF(i, k);
      }
    const SimTK::SpatialVec b = plant_.matter().calcBiasForFrameJacobian(state_, plant_.linkIndex(6), plant_.flangeInLink7());
    bias << b[1][0], b[1][1], b[1][2], b[0][0], b[0][1], b[0][2];
    const SimTK::Rotation Rs = plant_.link(6).getBodyRotation(state_);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = Rs.asMat33()(i, j);
  }
  // ẍ = J_A q̈ + J̇_A q̇ of the task x = (p, ZYX(R R0ᵀ)), from Simbody's kinematics.
  Vec6 taskAcceleration(const Vec7& qdd, const Mat3& R0) const {
    Mat6x7 J, JA;
    Vec6 bias, JAdot_qd;
    Mat3 R;
    flange(J, bias, R);
    geometricToAnalytical(eulerZYX(R * R0.transpose()), J, bias, qd_, JA, JAdot_qd);
    return JA * qdd + JAdot_qd;
  }

 private:
  SimbodyPlant plant_;
  SimTK::State state_;
  Vec7 q_, qd_;
};

class StrategiesVsSimbody : public ::testing::Test {
 protected:
  const Model model = buildModel(test::defaultParams());
  Data data;
  SimbodyArm arm;
  test::StateSampler sampler{test::defaultParams(), 99};

  // A state whose task Jacobian is well conditioned, its model terms, and a
  // reference orientation near the flange's.
  test::RandomState wellConditioned(Mat3& R0) {
    for (;;) {
      test::RandomState s = sampler.next();
      computeAllTerms(model, data, s.q, s.qd);
      // σ_min(J) = sqrt(λ_min(J Jᵀ)).
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(data.J * data.J.transpose(),
                                                                           Eigen::EigenvaluesOnly);
      if (eig.eigenvalues().minCoeff() < 0.05 * 0.05) continue;
      const Vec3 tilt(sampler.uniform(-0.3, 0.3), sampler.uniform(-0.3, 0.3), sampler.uniform(-0.3, 0.3));
      R0 = Eigen::AngleAxisd(tilt.norm(), tilt.normalized()).toRotationMatrix().transpose() *
           (data.oMj[6].R * model.flange_in_joint7.R);
      arm.set(s.q, s.qd);
      return s;
    }
  }
};

// (1) τ and τ + N τ0 give the same task acceleration in Simbody with the
// dynamically consistent N, and different ones with I − J#J.
TEST_F(StrategiesVsSimbody, DynamicallyConsistentNullSpace) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    Mat3 R0;
    const test::RandomState s = wellConditioned(R0);
    Mat6x7 JA;
    Vec6 unused;
    geometricToAnalytical(eulerZYX(data.oMj[6].R * model.flange_in_joint7.R * R0.transpose()), data.J, data.Jdot_qd,
                          s.qd, JA, unused);
    const Vec7 tau = 10.0 * s.x, tau0 = 20.0 * sampler.next().x;
    const Vec6 a = arm.taskAcceleration(arm.accelerations(tau), R0);
    const Vec6 b = arm.taskAcceleration(arm.accelerations(tau + dynamicallyConsistentProjector<6>(data.M, JA) * tau0), R0);
    ASSERT_LE((a - b).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, a.cwiseAbs().maxCoeff())) << "state " << n;
    const Vec6 c = arm.taskAcceleration(arm.accelerations(tau + pseudoinverseProjector<6>(JA) * tau0), R0);
    const double scale = (JA * data.M.llt().solve(tau0)).norm();
    ASSERT_GT((a - c).norm(), 1e-3 * scale) << "state " << n;
    // (2) J M⁻¹ N = 0, also for the relaxed (position-only) task.
    const Mat7 N6 = dynamicallyConsistentProjector<6>(data.M, JA);
    const Eigen::Matrix<double, 3, 7> Jp = JA.topRows<3>();
    const Mat7 N3 = dynamicallyConsistentProjector<3>(data.M, Jp);
    const Mat7 Minv = data.M.inverse();
    ASSERT_LE((JA * Minv * N6).cwiseAbs().maxCoeff(), 1e-10 * (JA * Minv).cwiseAbs().maxCoeff());
    ASSERT_LE((Jp * Minv * N3).cwiseAbs().maxCoeff(), 1e-10 * (Jp * Minv).cwiseAbs().maxCoeff());
  }
}

// none and nullspace without contact: Simbody's ẍ under the strategy's τ is
// ẍ_d + K_P e + K_D ė, eq. (22), whatever the residual.
TEST_F(StrategiesVsSimbody, CartesianStrategiesImposeTheClosedLoop) {
  for (const char* name : {"none", "nullspace"}) {
    for (int n = 0; n < 50; ++n) {
      Mat3 R0;
      const test::RandomState s = wellConditioned(R0);
      CartesianInverseDynamics task(model, R0, 170.0, 20.0);
      TaskReference ref;
      ref.p_m = (data.oMj[6].p + data.oMj[6].R * model.flange_in_joint7.p) + 0.01 * sampler.next().x.head<3>();
      ref.pd_m_per_s = 0.3 * sampler.next().x.head<3>();
      ref.pdd_m_per_s2 = 2.0 * sampler.next().x.head<3>();
      task.updateTask(data, s.qd, ref);
      MonitorConfig th;
      th.r_low.setConstant(0.1);
      CollisionMonitor monitor(th);
      const Vec7 r = 3.0 * sampler.next().x;
      monitor.update(0.0, r);  // CD > 1: nullspace reacts with K_R0 r
      ASSERT_GT(monitor.CD(), 1.0);
      auto strategy = makeStrategy(kindOf(name), ControlConfig{}, task);
      const Vec7 tau = strategy->torque({0.0, s.q, s.qd, r, monitor, data});
      // The task check below cannot see a null-space term: the reaction itself
      // must be N K_R0 r (eq. 24), N from null_space.h on the task's J_A.
      const Vec7 reaction = tau - makeStrategy(kindOf("none"), ControlConfig{}, task)->torque({0.0, s.q, s.qd, r, monitor, data});
      const Vec7 expected_reaction = std::string(name) == "none"
                                         ? Vec7::Zero()
                                         : Vec7(dynamicallyConsistentProjector<6>(data.M, task.analyticalJacobian()) *
                                                StrategyConfig{}.K_R0.cwiseProduct(r));
      ASSERT_TRUE(test::nearNormwise(reaction, expected_reaction, 1e-9)) << name << ", state " << n;
      if (std::string(name) == "nullspace") {
        ASSERT_GT(reaction.norm(), 1.0);
      }
      const Vec6 xdd = arm.taskAcceleration(arm.accelerations(tau), R0);
      Vec6 xdd_d;
      xdd_d << ref.pdd_m_per_s2, Vec3::Zero();
      const Vec6 expected = xdd_d + 170.0 * task.error() + 20.0 * task.errorRate();
      ASSERT_LE((xdd - expected).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, expected.cwiseAbs().maxCoeff()))
          << name << ", state " << n;
    }
  }
}

// reflex, relax at each level, stop: the torque is its equation, with g from
// Simbody (−Jᵀ F_g).
TEST_F(StrategiesVsSimbody, ReactionTorquesAreTheirEquations) {
  SimbodyPlant plant(test::defaultParams());
  SimTK::State st = plant.initialize();
  for (int n = 0; n < 50; ++n) {
    Mat3 R0;
    const test::RandomState s = wellConditioned(R0);
    plant.setJointState(st, s.q, s.qd);
    plant.system().realize(st, SimTK::Stage::Position);
    SimTK::Vector fg;
    plant.matter().multiplyBySystemJacobianTranspose(st, plant.gravity().getBodyForces(st), fg);
    const Vec7 g = -plant.jointEntries(fg);
    CartesianInverseDynamics task(model, R0, 170.0, 20.0);
    task.updateTask(data, s.qd, TaskReference{});
    const StrategyConfig gains;
    const Vec7 r = 5.0 * sampler.next().x;
    MonitorConfig th;
    th.r_low.setConstant(0.1);
    th.r_relax = 0.5;
    th.r_abort = 1e3;
    CollisionMonitor relaxed(th);
    ASSERT_EQ(relaxed.update(0.0, r), Mode::Relaxed);
    th.r_abort = 0.6;
    CollisionMonitor aborted(th);
    ASSERT_EQ(aborted.update(0.0, r), Mode::Aborted);
    const ControlInput in_aborted{0.0, s.q, s.qd, r, aborted, data};
    auto check = [&](const char* what, const Vec7& got, const Vec7& want) {
      ASSERT_TRUE(test::nearNormwise(got, want, 1e-9)) << what << ", state " << n;
    };
    check("reflex, eq. (9) + damping", makeStrategy(kindOf("reflex", gains), ControlConfig{}, task)->torque(in_aborted),
          g + gains.K_R.cwiseProduct(r) - gains.K_V_reflex.cwiseProduct(s.qd));
    check("relax, aborted, eq. (26)", makeStrategy(kindOf("relax", gains), ControlConfig{}, task)->torque(in_aborted),
          gains.K_R.cwiseProduct(r) - gains.K_V.cwiseProduct(s.qd) + g);
    check("stop", makeStrategy(kindOf("stop", gains), ControlConfig{}, task)->torque(in_aborted), g - gains.K_V.cwiseProduct(s.qd));
    // Relaxed: the position-only task is imposed (Simbody's p̈ = p̈_d + K_P e_p + K_D ė_p) and the
    // orientation is free; the null-space torque of eq. (24) does not disturb the position.
    const Vec7 tau_rel = makeStrategy(kindOf("relax", gains), ControlConfig{}, task)->torque({0.0, s.q, s.qd, r, relaxed, data});
    const Vec6 xdd = arm.taskAcceleration(arm.accelerations(tau_rel), R0);
    const Vec3 expected = 170.0 * task.error().head<3>() + 20.0 * task.errorRate().head<3>();
    ASSERT_LE((xdd.head<3>() - expected).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, expected.cwiseAbs().maxCoeff()));
  }
}

}  // namespace
}  // namespace lwr
