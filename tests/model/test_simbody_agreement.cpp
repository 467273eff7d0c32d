// The Eigen kernels equal Simbody's computations on the same arm (the plant
// the experiments run in), at random states within the joint limits.
#include <gtest/gtest.h>

#include "model/simbody_plant.h"
// Eigen side after Simbody (docs/design.md sec. 9.3: no global using namespace SimTK).
#include <Eigen/Cholesky>

#include "model/coriolis.h"
#include "model/crba.h"
#include "model/gravity.h"
#include "model/jacobian.h"
#include "model/kinematics.h"
#include "model/rnea.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

constexpr double kTol = 1e-9;

Vec3 toEigen(const SimTK::Vec3& v) { return Vec3(v[0], v[1], v[2]); }

// Every test runs on both exact rotor models of the plant.
class SimbodyAgreement : public ::testing::TestWithParam<RotorModel> {
 protected:
  SimbodyAgreement() : plant(test::defaultParams(), GetParam()) { state = plant.initialize(); }

  bool implicitRotors() const { return plant.rotorModel() == RotorModel::ImplicitArmature; }

  // q̈ of the plant (Simbody's forward dynamics) under joint torques τ.
  Vec7 accelerations(const Vec7& q, const Vec7& qd, const Vec7& tau) {
    plant.setJointState(state, q, qd);
    plant.setJointTorques(state, tau);
    plant.system().realize(state, SimTK::Stage::Acceleration);
    Vec7 qdd;
    for (int k = 0; k < kNumJoints; ++k) qdd[k] = plant.link(k).getOneUDot(state, 0);
    return qdd;
  }

  // P maps joint speeds to the system's speeds (each rotor moves with its joint).
  SimTK::Vector lift(const Vec7& joint) const {
    SimTK::Vector out(plant.matter().getNumMobilities(), 0.0);
    for (int k = 0; k < kNumJoints; ++k) {
      out[plant.link(k).getFirstUIndex(state)] = joint[k];
      if (plant.hasRotor(k)) out[plant.rotor(k).getFirstUIndex(state)] = joint[k];
    }
    return out;
  }
  // Pᵀ: generalized forces of the system seen by the joints.
  Vec7 project(const SimTK::Vector& f) const {
    Vec7 out;
    for (int k = 0; k < kNumJoints; ++k) {
      out[k] = f[plant.link(k).getFirstUIndex(state)];
      if (plant.hasRotor(k)) out[k] += f[plant.rotor(k).getFirstUIndex(state)];
    }
    return out;
  }

  void setState(const Vec7& q, const Vec7& qd) {
    plant.setJointState(state, q, qd);
    plant.system().realize(state, SimTK::Stage::Velocity);
  }

  SimbodyPlant plant;
  SimTK::State state;
  Model model = buildModel(test::defaultParams());
  Data data;
  test::StateSampler sampler{test::defaultParams()};
};

// The plant's joint-space inertia, extracted from its forward dynamics:
// q̈(τ = e_j) - q̈(τ = 0) is column j of M⁻¹, whatever carries the rotors.
TEST_P(SimbodyAgreement, MassMatrixIncludingRotors) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const Vec7 a0 = accelerations(s.q, Vec7::Zero(), Vec7::Zero());
    Mat7 Minv;
    for (int j = 0; j < kNumJoints; ++j) Minv.col(j) = accelerations(s.q, Vec7::Zero(), Vec7::Unit(j)) - a0;
    const Mat7 M = Minv.inverse();
    ASSERT_TRUE(test::nearNormwise(crba(model, data, s.q), M, 1e-8)) << "state " << n;
    if (!implicitRotors()) {
      // The constrained plant also has the rotors as bodies: Pᵀ M_system P.
      setState(s.q, s.qd);
      SimTK::Matrix Ms;
      plant.matter().calcM(state, Ms);
      Mat7 Mp;
      for (int j = 0; j < kNumJoints; ++j) Mp.col(j) = project(Ms * lift(Vec7::Unit(j)));
      ASSERT_TRUE(test::nearNormwise(crba(model, data, s.q), Mp, kTol));
    }
  }
}

TEST_P(SimbodyAgreement, GravityCoriolisAndInverseDynamics) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    setState(s.q, s.qd);
    // g = -Jᵀ F_g.
    SimTK::Vector fg;
    plant.matter().multiplyBySystemJacobianTranspose(state, plant.gravity().getBodyForces(state), fg);
    const Vec7 g = -project(fg);
    ASSERT_TRUE(test::nearNormwise(computeGravity(model, data, s.q), g, kTol)) << "state " << n;
    // C q̇: the residual with no applied forces and zero accelerations.
    SimTK::Vector residual;
    plant.matter().calcResidualForceIgnoringConstraints(state, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(),
                                                        SimTK::Vector(), residual);
    const Vec7 Cqd = project(residual);
    ASSERT_TRUE(test::nearNormwise(coriolisTimesVector(model, data, s.q, s.qd, s.qd), Cqd, kTol));
    // Inverse dynamics with accelerations (rotor accelerations equal the
    // joints'; the implicit armature is not a body, so B q̈ is added here).
    const Vec7 qdd = 10.0 * s.x;
    plant.matter().calcResidualForceIgnoringConstraints(state, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(),
                                                        lift(qdd), residual);
    Vec7 tau_simbody = project(residual) + g;
    if (implicitRotors()) tau_simbody += test::defaultParams().rotor_inertia_kg_m2.cwiseProduct(qdd);
    ASSERT_TRUE(test::nearNormwise(Vec7(rnea(model, data, s.q, s.qd, qdd)), tau_simbody, kTol));
    // Kinetic energy, rotors included.
    const double T = plant.kineticEnergy(state);
    ASSERT_NEAR(kineticEnergy(model, data, s.q, s.qd), T, kTol * std::max(1.0, T));
  }
}

TEST_P(SimbodyAgreement, LinkPosesJacobianAndBias) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    setState(s.q, s.qd);
    forwardKinematics(model, data, s.q);
    for (int k = 0; k < kNumJoints; ++k) {
      const SimTK::Transform X = plant.link(k).getBodyTransform(state);
      const Pose P = linkPose(model, data, k);
      Mat3 R;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R(i, j) = X.R().asMat33()(i, j);
      ASSERT_LE((P.p - toEigen(X.p())).cwiseAbs().maxCoeff(), kTol) << "link " << k + 1;
      ASSERT_LE((P.R - R).cwiseAbs().maxCoeff(), kTol) << "link " << k + 1;
    }
    SimTK::Matrix JF;  // rows 0-2 angular, 3-5 linear
    plant.matter().calcFrameJacobian(state, plant.linkIndex(kNumJoints - 1), plant.flangeInLink7(), JF);
    Mat6x7 J;
    for (int k = 0; k < kNumJoints; ++k) {
      const int u = plant.link(k).getFirstUIndex(state);
      for (int i = 0; i < 3; ++i) {
        J(i, k) = JF(3 + i, u);
        J(3 + i, k) = JF(i, u);
      }
    }
    const Mat6x7& Je = flangeJacobian(model, data, s.q);
    ASSERT_LE((Je - J).cwiseAbs().maxCoeff(), kTol * std::max(1.0, J.cwiseAbs().maxCoeff()));
    const SimTK::SpatialVec b =
        plant.matter().calcBiasForFrameJacobian(state, plant.linkIndex(kNumJoints - 1), plant.flangeInLink7());
    Vec6 bias;
    bias << toEigen(b[1]), toEigen(b[0]);
    ASSERT_TRUE(test::nearNormwise(flangeJacobianDotTimesVelocity(model, data, s.q, s.qd), bias, kTol));
  }
}

// The plant moves as (M_link + B) q̈ = τ - C q̇ - g: Simbody's forward
// dynamics equals the Eigen model's.
TEST_P(SimbodyAgreement, ForwardDynamicsWithRotors) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const Vec7 tau = 20.0 * s.x;
    const Vec7 qdd_simbody = accelerations(s.q, s.qd, tau);
    if (!implicitRotors()) {
      Vec7 qdd_rotor;
      for (int k = 0; k < kNumJoints; ++k)
        qdd_rotor[k] = plant.hasRotor(k) ? plant.rotor(k).getOneUDot(state, 0) : qdd_simbody[k];
      ASSERT_TRUE(test::nearNormwise(qdd_rotor, qdd_simbody, kTol)) << "rotors follow their joints";
    }
    const Vec7 rhs = tau - coriolisTimesVector(model, data, s.q, s.qd, s.qd) - computeGravity(model, data, s.q);
    const Vec7 qdd = crba(model, data, s.q).llt().solve(rhs);
    ASSERT_TRUE(test::nearNormwise(qdd_simbody, qdd, kTol)) << "state " << n;
  }
}

// Both rotor models integrate to the same motion: 0.5 s under held torques
// that change every 10 ms (a gravity-compensated swing), accuracy 1e-9.
Vec7 simulateSwing(RotorModel rotors) {
  struct Swing : SimTK::PeriodicEventHandler {
    Swing(const SimbodyPlant& p, const Model& m) : PeriodicEventHandler(0.01), plant(p), model(m) {}
    void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
      Data d;
      Vec7 tau = computeGravity(model, d, plant.jointQ(s));
      for (int k = 0; k < kNumJoints; ++k) tau[k] += 2.0 * std::sin(10.0 * s.getTime() + k);
      plant.setJointTorques(s, tau);
    }
    const SimbodyPlant& plant;
    const Model& model;
  };
  const Model model = buildModel(test::defaultParams());
  SimbodyPlant plant(test::defaultParams(), rotors);
  plant.system().addEventHandler(new Swing(plant, model));
  SimTK::State s = plant.initialize();
  Vec7 q0;
  q0 << 0.1, 0.6, -0.2, -1.1, 0.3, 0.7, 0.0;
  plant.setJointState(s, q0, Vec7::Zero());
  SimTK::RungeKuttaMersonIntegrator integ(plant.system());
  integ.setAccuracy(1e-9);
  SimTK::TimeStepper ts(plant.system(), integ);
  ts.initialize(s);
  ts.stepTo(0.5);
  return plant.jointQ(ts.getState());
}

TEST(SimbodyPlant, RotorModelsGiveTheSameMotion) {
  const Vec7 a = simulateSwing(RotorModel::ImplicitArmature);
  const Vec7 b = simulateSwing(RotorModel::ConstrainedBodies);
  EXPECT_TRUE(test::nearNormwise(a, b, 1e-7));
  EXPECT_GT((a - Vec7(0.1, 0.6, -0.2, -1.1, 0.3, 0.7, 0.0)).norm(), 0.05) << "the arm must actually move";
}

TEST(SimbodyPlant, ImplicitArmatureRefusesForeignForces) {
  SimbodyPlant plant(test::defaultParams(), RotorModel::ImplicitArmature);
  SimTK::Force::MobilityConstantForce extra(plant.forces(), plant.link(1), 1.0);
  EXPECT_THROW(plant.initialize(), std::logic_error);
}

INSTANTIATE_TEST_SUITE_P(RotorModels, SimbodyAgreement,
                         ::testing::Values(RotorModel::ImplicitArmature, RotorModel::ConstrainedBodies),
                         [](const ::testing::TestParamInfo<RotorModel>& info) {
                           return info.param == RotorModel::ImplicitArmature ? std::string("ImplicitArmature")
                                                                             : std::string("ConstrainedBodies");
                         });

}  // namespace
}  // namespace lwr
