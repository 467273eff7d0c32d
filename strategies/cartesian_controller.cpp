#include "strategies/cartesian_controller.h"

#include <Eigen/Cholesky>

#include "model/all_terms.h"
#include "model/kinematics.h"
#include "model/task_pose.h"

namespace lwr {

CartesianInverseDynamics::CartesianInverseDynamics(const Model& model, const Mat3& R0, double Kp_per_s2,
                                                   double Kd_per_s)
    : model_(model), R0_(R0), Kp_(Kp_per_s2), Kd_(Kd_per_s) {}

const Vec7& CartesianInverseDynamics::torque(const Vec7& q, const Vec7& qd, const TaskReference& ref,
                                             const Vec7& tau0) {
  computeAllTerms(model_, data_, q, qd);
  const Pose flange = flangePose(model_, data_);
  const Vec3 phi = eulerZYX(flange.R * R0_.transpose());
  Mat6x7 J;
  Vec6 Jdot_qd;
  geometricToAnalytical(phi, data_.J, data_.Jdot_qd, qd, J, Jdot_qd);

  x_ << flange.p, phi;
  x_d_ << ref.p_m, Vec3::Zero();
  e_ = x_d_ - x_;  // φ is already wrapped to (−π, π] and φ_d = 0
  Vec6 xd_d, xdd_d;
  xd_d << ref.pd_m_per_s, Vec3::Zero();
  xdd_d << ref.pdd_m_per_s2, Vec3::Zero();
  ed_ = xd_d - J * qd;

  // Λ and H_M from one Cholesky factorisation of M and one of Λ⁻¹.
  const Eigen::LLT<Mat7> Mllt(data_.M);
  const Eigen::Matrix<double, 7, 6> MinvJT = Mllt.solve(J.transpose());
  const Eigen::Matrix<double, 6, 6> Lambda_inv = J * MinvJT;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> Lllt(Lambda_inv);
  const Eigen::Matrix<double, 6, 7> H = Lllt.solve(MinvJT.transpose());  // Λ J M⁻¹ (M symmetric)

  const Vec6 F = Lllt.solve(Vec6(xdd_d + Kp_ * e_ + Kd_ * ed_ - Jdot_qd)) + H * data_.Cqd;  // (21)
  tau_ = J.transpose() * F + data_.g + tau0 - J.transpose() * (H * tau0);                  // (20)
  return tau_;
}

}  // namespace lwr
