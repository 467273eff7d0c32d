// Identities the Eigen kernels must satisfy, checked against independent
// computations (finite differences, energy, closed forms, published values).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "model/coriolis.h"
#include "model/crba.h"
#include "model/gravity.h"
#include "model/jacobian.h"
#include "model/kinematics.h"
#include "model/rnea.h"
#include "model/task_pose.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

class DynamicsIdentities : public ::testing::Test {
 protected:
  const LwrParameters& params = test::defaultParams();
  Model model = buildModel(params);
  Data data;
  test::StateSampler sampler{params};
};

// Reference values computed outside the project's loader (from the Gaz et
// al. KUKA model and the DH table, model/lwr4_params_sources.md sec. 2.3):
// a frame or sign misreading shared by the Eigen and Simbody sides cannot pass.
TEST_F(DynamicsIdentities, GravityReferenceArmHorizontal) {
  Vec7 q = Vec7::Zero();
  q[1] = M_PI / 2;
  Vec7 ref;
  ref << 0.0, -47.257, -0.404, 13.354, -0.408, -0.280, -0.009;
  EXPECT_LE((computeGravity(model, data, q) - ref).cwiseAbs().maxCoeff(), 1e-3);  // the reference's digits
}

TEST_F(DynamicsIdentities, FlangeAtCandlePose) {
  forwardKinematics(model, data, Vec7::Zero());
  const Pose f = flangePose(model, data);
  EXPECT_LE((f.p - Vec3(0.0, 0.0, 1.1785)).norm(), 1e-12);
  EXPECT_LE((f.R - Mat3::Identity()).norm(), 1e-12);
  // DH frame origins of model/lwr4_params_sources.md sec. 1.1.
  const double z[kNumJoints] = {0.3105, 0.3105, 0.7105, 0.7105, 1.1005, 1.1005, 1.1005};
  for (int k = 0; k < kNumJoints; ++k) EXPECT_NEAR(linkPose(model, data, k).p.z(), z[k], 1e-12) << "link " << k + 1;
  Mat3 R1;  // x1 = x0, y1 = +z0, z1 = -y0
  R1 << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_LE((linkPose(model, data, 0).R - R1).norm(), 1e-12);
}

// Gravity is the gradient of the potential energy U = -Σ m_k a_gᵀ c_k.
TEST_F(DynamicsIdentities, GravityIsGradientOfPotential) {
  auto potential = [&](const Vec7& q) {
    forwardKinematics(model, data, q);
    double U = 0.0;
    for (int k = 0; k < kNumJoints; ++k) {
      const Pose X = linkPose(model, data, k);
      U -= params.links[k].mass_kg * params.gravity_m_per_s2.dot(X.p + X.R * params.links[k].com_m);
    }
    return U;
  };
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const Vec7 q = sampler.next().q;
    Vec7 fd;
    const double h = 1e-6;
    for (int i = 0; i < kNumJoints; ++i) {
      Vec7 dq = Vec7::Zero();
      dq[i] = h;
      fd[i] = (potential(q + dq) - potential(q - dq)) / (2 * h);
    }
    ASSERT_TRUE(test::nearNormwise(computeGravity(model, data, q), fd, 1e-7));
  }
}

TEST_F(DynamicsIdentities, RneaEqualsCrbaPlusBiasTerms) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const Vec7 qdd = 10.0 * s.x;
    const Vec7 expected = crba(model, data, s.q) * qdd + coriolisTimesVector(model, data, s.q, s.qd, s.qd) +
                          computeGravity(model, data, s.q);
    ASSERT_TRUE(test::nearNormwise(Vec7(rnea(model, data, s.q, s.qd, qdd)), expected, 1e-12));
    // Column j of M is RNEA(q, 0, e_j) - g.
    Vec7 e = Vec7::Zero();
    e[3] = 1.0;
    const Vec7 g = computeGravity(model, data, s.q);
    const Vec7 col = rnea(model, data, s.q, Vec7::Zero(), e) - g;
    ASSERT_TRUE(test::nearNormwise(col, Vec7(crba(model, data, s.q).col(3)), 1e-12));
  }
}

TEST_F(DynamicsIdentities, MassMatrixSymmetricPositiveDefinite) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const Mat7 M = crba(model, data, sampler.next().q);
    // (Symmetric by construction: crba writes both triangles.)
    const Eigen::SelfAdjointEigenSolver<Mat7> eig(M);
    // B alone bounds the smallest eigenvalue from below (M_link is PSD).
    ASSERT_GE(eig.eigenvalues().minCoeff(), params.rotor_inertia_kg_m2.minCoeff() * (1 - 1e-12));
    ASSERT_EQ(Eigen::LLT<Mat7>(M).info(), Eigen::Success);
  }
}

TEST_F(DynamicsIdentities, KineticEnergyIsQuadraticForm) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const double T = kineticEnergy(model, data, s.q, s.qd);
    const double Tm = 0.5 * s.qd.dot(crba(model, data, s.q) * s.qd);
    ASSERT_NEAR(T, Tm, 1e-12 * std::max(1.0, Tm));
  }
}

// Ṁ along q̇ by central differences of the CRBA.
Mat7 massMatrixRate(const Model& model, Data& data, const Vec7& q, const Vec7& qd, double h = 1e-6) {
  const Mat7 Mp = crba(model, data, q + h * qd);
  const Mat7 Mm = crba(model, data, q - h * qd);
  return (Mp - Mm) / (2 * h);
}

TEST_F(DynamicsIdentities, CTqdEqualsGradientOfKineticEnergy) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    Vec7 fd;
    const double h = 1e-6;
    for (int i = 0; i < kNumJoints; ++i) {
      Vec7 dq = Vec7::Zero();
      dq[i] = h;
      fd[i] = (kineticEnergy(model, data, s.q + dq, s.qd) - kineticEnergy(model, data, s.q - dq, s.qd)) / (2 * h);
    }
    const Vec7 CTqd = coriolisTransposeTimesVelocity(model, data, s.q, s.qd);
    ASSERT_TRUE(test::nearNormwise(CTqd, fd, 1e-7)) << "state " << n;
    // coriolis.cpp sets entry 1 to 0 because T does not depend on q1 (vertical
    // first axis): the differences, which know nothing of that, must agree.
    EXPECT_LE(std::abs(fd[0]), 1e-7 * std::max(1.0, fd.cwiseAbs().maxCoeff())) << "state " << n;
  }
}

TEST_F(DynamicsIdentities, CTqdEqualsMdotQdMinusCqd) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const Vec7 expected =
        massMatrixRate(model, data, s.q, s.qd) * s.qd - coriolisTimesVector(model, data, s.q, s.qd, s.qd);
    ASSERT_TRUE(test::nearNormwise(Vec7(coriolisTransposeTimesVelocity(model, data, s.q, s.qd)), expected, 1e-7));
  }
}

// yᵀ(Ṁ − 2C)x = −xᵀ(Ṁ − 2C)y for random x, y (q̇ᵀ(Ṁ − 2C)q̇ = 0 alone cannot fail).
TEST_F(DynamicsIdentities, MdotMinusTwoCIsSkewSymmetric) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const Vec7 y = sampler.next().x;
    const Mat7 Md = massMatrixRate(model, data, s.q, s.qd);
    const Vec7 Cx = coriolisTimesVector(model, data, s.q, s.qd, s.x);
    const Vec7 Cy = coriolisTimesVector(model, data, s.q, s.qd, y);
    const double a = y.dot(Md * s.x - 2 * Cx);
    const double b = -s.x.dot(Md * y - 2 * Cy);
    const double scale = std::max(1.0, std::abs(y.dot(Md * s.x)));
    ASSERT_NEAR(a, b, 1e-7 * scale) << "state " << n;
    // C(q, q̇) is linear in its second argument.
    const Vec7 Cxy = coriolisTimesVector(model, data, s.q, s.qd, s.x + 2 * y);
    ASSERT_TRUE(test::nearNormwise(Cxy, Vec7(Cx + 2 * Cy), 1e-12));
  }
}

// Rotation R = Rz(a) Ry(b) Rx(c).
Mat3 rotationZYX(const Vec3& phi) {
  return (Eigen::AngleAxisd(phi[0], Vec3::UnitZ()) * Eigen::AngleAxisd(phi[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(phi[2], Vec3::UnitX()))
      .toRotationMatrix();
}

TEST_F(DynamicsIdentities, EulerZYXRoundTrip) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const Vec3 phi(sampler.uniform(-3.1, 3.1), sampler.uniform(-1.5, 1.5), sampler.uniform(-3.1, 3.1));
    ASSERT_LE((eulerZYX(rotationZYX(phi)) - phi).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// A reference orientation near the state's own, so the Euler angles stay away
// from their singularity (as on the paper's path, where φ ≈ 0).
Mat3 nearbyReference(const Model& model, Data& data, const Vec7& q, test::StateSampler& sampler) {
  forwardKinematics(model, data, q);
  const Vec3 tilt(sampler.uniform(-0.6, 0.6), sampler.uniform(-0.6, 0.6), sampler.uniform(-0.6, 0.6));
  return rotationZYX(tilt).transpose() * flangePose(model, data).R;
}

TEST_F(DynamicsIdentities, AnalyticalJacobianAgainstFiniteDifferences) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const Mat3 R0 = nearbyReference(model, data, s.q, sampler);
    const double h = 1e-6;
    const Vec6 fd = (taskPose(model, data, s.q + h * s.qd, R0) - taskPose(model, data, s.q - h * s.qd, R0)) / (2 * h);
    const Vec6 JAqd = analyticalJacobian(model, data, s.q, R0) * s.qd;
    ASSERT_TRUE(test::nearNormwise(JAqd, fd, 1e-7)) << "state " << n;
  }
}

TEST_F(DynamicsIdentities, AnalyticalJacobianDotAgainstSecondDifference) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const Mat3 R0 = nearbyReference(model, data, s.q, sampler);
    const double h = 1e-4;
    // d²/dt² x(q + t q̇) at t = 0 is J̇_A q̇ (q̈ = 0).
    const Vec6 fd = (taskPose(model, data, s.q + h * s.qd, R0) - 2 * taskPose(model, data, s.q, R0) +
                     taskPose(model, data, s.q - h * s.qd, R0)) /
                    (h * h);
    const Vec6 bias = analyticalJacobianDotTimesVelocity(model, data, s.q, s.qd, R0);
    ASSERT_TRUE(test::nearNormwise(bias, fd, 1e-5)) << "state " << n;
  }
}

// The geometric Jacobian's linear rows against differences of the flange
// position; its angular rows against the rotation's derivative (Ṙ Rᵀ = [ω]×).
TEST_F(DynamicsIdentities, GeometricJacobianAgainstFiniteDifferences) {
  for (int n = 0; n < test::kNumRandomStates; ++n) {
    const test::RandomState s = sampler.next();
    const double h = 1e-6;
    forwardKinematics(model, data, s.q + h * s.qd);
    const Pose fp = flangePose(model, data);
    forwardKinematics(model, data, s.q - h * s.qd);
    const Pose fm = flangePose(model, data);
    forwardKinematics(model, data, s.q);
    const Mat3 W = (fp.R - fm.R) / (2 * h) * flangePose(model, data).R.transpose();
    Vec6 fd;
    fd << (fp.p - fm.p) / (2 * h), Vec3(W(2, 1), W(0, 2), W(1, 0));
    ASSERT_TRUE(test::nearNormwise(Vec6(flangeJacobian(model, data, s.q) * s.qd), fd, 1e-7));
  }
}

}  // namespace
}  // namespace lwr
