#include "model/task_pose.h"

#include <cmath>

#include "model/jacobian.h"
#include "model/kinematics.h"

namespace lwr {

Vec3 eulerZYX(const Mat3& R) {
  const double phi1 = std::atan2(R(1, 0), R(0, 0));
  const double phi2 = std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2)));
  const double phi3 = std::atan2(R(2, 1), R(2, 2));
  return Vec3(phi1, phi2, phi3);
}

Mat3 eulerZYXRateMatrix(const Vec3& phi) {
  const double c1 = std::cos(phi[0]), s1 = std::sin(phi[0]);
  const double c2 = std::cos(phi[1]), s2 = std::sin(phi[1]);
  Mat3 T;
  T << 0.0, -s1, c1 * c2,
       0.0, c1, s1 * c2,
       1.0, 0.0, -s2;
  return T;
}

// Ṫ(φ, φ̇) for the ZYX rate matrix above.
Mat3 eulerZYXRateMatrixDot(const Vec3& phi, const Vec3& phid) {
  const double c1 = std::cos(phi[0]), s1 = std::sin(phi[0]);
  const double c2 = std::cos(phi[1]), s2 = std::sin(phi[1]);
  Mat3 Td;
  Td << 0.0, -c1 * phid[0], -s1 * c2 * phid[0] - c1 * s2 * phid[1],
        0.0, -s1 * phid[0], c1 * c2 * phid[0] - s1 * s2 * phid[1],
        0.0, 0.0, -c2 * phid[1];
  return Td;
}

Vec6 taskPose(const Model& model, Data& data, const Vec7& q, const Mat3& R0) {
  forwardKinematics(model, data, q);
  const Pose f = flangePose(model, data);
  Vec6 x;
  x << f.p, eulerZYX(f.R * R0.transpose());
  return x;
}

void geometricToAnalytical(const Vec3& phi, const Mat6x7& J, const Vec6& Jdot_qd, const Vec7& qd, Mat6x7& JA,
                           Vec6& JAdot_qd) {
  const Mat3 Tinv = eulerZYXRateMatrix(phi).inverse();
  JA.topRows<3>() = J.topRows<3>();
  JA.bottomRows<3>() = Tinv * J.bottomRows<3>();
  const Vec3 phid = JA.bottomRows<3>() * qd;
  JAdot_qd.head<3>() = Jdot_qd.head<3>();
  JAdot_qd.tail<3>() = Tinv * (Jdot_qd.tail<3>() - eulerZYXRateMatrixDot(phi, phid) * phid);
}

Mat6x7 analyticalJacobian(const Model& model, Data& data, const Vec7& q, const Mat3& R0) {
  const Mat6x7 J = flangeJacobian(model, data, q);
  const Vec3 phi = eulerZYX(flangePose(model, data).R * R0.transpose());
  Mat6x7 JA;
  Vec6 unused;
  geometricToAnalytical(phi, J, Vec6::Zero(), Vec7::Zero(), JA, unused);
  return JA;
}

Vec6 analyticalJacobianDotTimesVelocity(const Model& model, Data& data, const Vec7& q, const Vec7& qd,
                                        const Mat3& R0) {
  const Vec6 bias = flangeJacobianDotTimesVelocity(model, data, q, qd);  // runs forwardKinematics
  const Vec3 phi = eulerZYX(flangePose(model, data).R * R0.transpose());
  const Mat6x7 J = flangeJacobianGivenKinematics(model, data);
  Mat6x7 JA;
  Vec6 out;
  geometricToAnalytical(phi, J, bias, qd, JA, out);
  return out;
}

}  // namespace lwr
