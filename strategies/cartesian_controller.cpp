#include "strategies/cartesian_controller.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "model/kinematics.h"
#include "model/task_pose.h"

namespace lwr {

CartesianInverseDynamics::CartesianInverseDynamics(const Model& model, const Mat3& R0, double Kp_per_s2,
                                                   double Kd_per_s)
    : model_(model), R0_(R0), Kp_(Kp_per_s2), Kd_(Kd_per_s) {}

void CartesianInverseDynamics::updateTask(const Data& terms, const Vec7& qd, const TaskReference& ref) {
  M_llt_.compute(terms.M);
  const Pose flange = flangePose(model_, terms);
  const Vec3 phi = eulerZYX(flange.R * R0_.transpose());
  geometricToAnalytical(phi, terms.J, terms.Jdot_qd, qd, J_, Jdot_qd_);
  x_ << flange.p, phi;
  x_d_ << ref.p_m, ref.phi_rad;
  e_ = x_d_ - x_;
  // φ lies in (−π, π]; with φ_d ≠ 0 the difference of an angle that wrapped
  // is brought back into [−π, π] (with φ_d = 0 it already is: no change).
  for (int i = 3; i < 6; ++i) {
    if (e_[i] > M_PI) e_[i] -= 2.0 * M_PI;
    else if (e_[i] < -M_PI) e_[i] += 2.0 * M_PI;
  }
  Vec6 xd_d;
  xd_d << ref.pd_m_per_s, ref.phid_rad_per_s;
  xdd_d_ << ref.pdd_m_per_s2, ref.phidd_rad_per_s2;
  ed_ = xd_d - J_ * qd;
}

template <int m>
Vec7 CartesianInverseDynamics::taskTorque(const Data& terms, const Vec7& tau0, NullProjector projector) const {
  using MatMx7 = Eigen::Matrix<double, m, kNumJoints>;
  using VecM = Eigen::Matrix<double, m, 1>;
  const MatMx7 J = J_.topRows<m>();
  // Λ and H_M from the tick's Cholesky factorisation of M (updateTask) and one
  // of Λ⁻¹ (eq. 18).
  const Eigen::Matrix<double, kNumJoints, m> MinvJT = M_llt_.solve(J.transpose());
  const Eigen::LLT<Eigen::Matrix<double, m, m>> Lllt(J * MinvJT);
  const MatMx7 H = Lllt.solve(MinvJT.transpose());  // Λ J M⁻¹ (M symmetric)
  const VecM xdd_cmd = xdd_d_.head<m>() + Kp_ * e_.head<m>() + Kd_ * ed_.head<m>() - Jdot_qd_.head<m>();
  const VecM F = Lllt.solve(xdd_cmd) + H * terms.Cqd;  // (21)
  const Vec7 tau_null = projector == NullProjector::Dynamic ? Vec7(tau0 - J.transpose() * (H * tau0))
                                                            : Vec7(pseudoinverseProjector<m>(J) * tau0);
  return J.transpose() * F + terms.g + tau_null;  // (20)
}

Vec7 CartesianInverseDynamics::torque(const Data& terms, const Vec7& tau0, TaskSpace task,
                                      NullProjector projector) const {
  return task == TaskSpace::Full ? taskTorque<6>(terms, tau0, projector) : taskTorque<3>(terms, tau0, projector);
}

}  // namespace lwr
