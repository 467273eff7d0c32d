// The Eigen kernels equal Simbody's computations on the same arm (the plant
// the experiments run in), at random states within the joint limits.
#include <gtest/gtest.h>

#include "model/simbody_plant.h"
// Eigen side after Simbody (build-notes item 3: no global using namespace SimTK).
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

class SimbodyAgreement : public ::testing::Test {
 protected:
  SimbodyAgreement() : plant(test::defaultParams()), applied(plant.forces(), plant.matter()) {
    state = plant.initialize();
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
  SimTK::Force::DiscreteForces applied;
  SimTK::State state;
  Model model = buildModel(test::defaultParams());
  Data data;
  test::StateSampler sampler{test::defaultParams()};
};

TEST_F(SimbodyAgreement, MassMatrixIncludingRotors) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    setState(s.q, s.qd);
    SimTK::Matrix Ms;
    plant.matter().calcM(state, Ms);
    Mat7 M;  // Pᵀ M_system P
    for (int j = 0; j < kNumJoints; ++j) {
      Vec7 e = Vec7::Zero();
      e[j] = 1.0;
      M.col(j) = project(Ms * lift(e));
    }
    ASSERT_TRUE(test::nearNormwise(crba(model, data, s.q), M, kTol)) << "state " << n;
  }
}

TEST_F(SimbodyAgreement, GravityCoriolisAndInverseDynamics) {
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
    // Inverse dynamics with accelerations (rotor accelerations equal the joints').
    const Vec7 qdd = 10.0 * s.x;
    plant.matter().calcResidualForceIgnoringConstraints(state, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(),
                                                        lift(qdd), residual);
    ASSERT_TRUE(test::nearNormwise(Vec7(rnea(model, data, s.q, s.qd, qdd)), Vec7(project(residual) + g), kTol));
    // Kinetic energy, rotors included.
    const double T = plant.matter().calcKineticEnergy(state);
    ASSERT_NEAR(kineticEnergy(model, data, s.q, s.qd), T, kTol * std::max(1.0, T));
  }
}

TEST_F(SimbodyAgreement, LinkPosesJacobianAndBias) {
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

// The plant with its rotor constraint moves as (M_link + B) q̈ = τ - C q̇ - g:
// Simbody's forward dynamics equals the Eigen model's.
TEST_F(SimbodyAgreement, ForwardDynamicsWithRotorConstraint) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const Vec7 tau = 20.0 * s.x;
    SimTK::Vector f(plant.matter().getNumMobilities(), 0.0);
    for (int k = 0; k < kNumJoints; ++k) f[plant.link(k).getFirstUIndex(state)] = tau[k];
    plant.setJointState(state, s.q, s.qd);
    applied.setAllMobilityForces(state, f);
    plant.system().realize(state, SimTK::Stage::Acceleration);
    Vec7 qdd_simbody, qdd_rotor;
    for (int k = 0; k < kNumJoints; ++k) {
      qdd_simbody[k] = plant.link(k).getOneUDot(state, 0);
      qdd_rotor[k] = plant.hasRotor(k) ? plant.rotor(k).getOneUDot(state, 0) : qdd_simbody[k];
    }
    ASSERT_TRUE(test::nearNormwise(qdd_rotor, qdd_simbody, kTol)) << "rotors follow their joints";
    const Vec7 rhs = tau - coriolisTimesVector(model, data, s.q, s.qd, s.qd) - computeGravity(model, data, s.q);
    const Vec7 qdd = crba(model, data, s.q).llt().solve(rhs);
    ASSERT_TRUE(test::nearNormwise(qdd_simbody, qdd, kTol)) << "state " << n;
  }
}

}  // namespace
}  // namespace lwr
