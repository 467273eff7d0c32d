#pragma once
// Cartesian inverse-dynamics control with null-space torques, De Luca &
// Ferrajoli 2008, eqs. (18)-(22):
//   τ = Jᵀ F_cart + g + (I − Jᵀ H_M) τ0,                         (20)
//   F_cart = Λ [ẍ_d + K_P e + K_D ė − J̇ q̇] + Λ J M⁻¹ C q̇,        (21)
//   Λ = (J M⁻¹ Jᵀ)⁻¹,  H_M = Λ J M⁻¹,                             (18)
// so that, without external forces, ë + K_D ė + K_P e = 0 (22) whatever τ0.
// The full task is x = (p, φ), m = 6, φ = ZYX angles of R R_0ᵀ
// (model/task_pose.h), R_0 fixed; the paper's line keeps the orientation
// (φ_d = 0), other paths give φ_d(t) and its derivatives; the
// relaxed task (eq. 26) is the position p alone, m_r = 3, with J_rel, Λ_rel,
// H_M,rel built the same way from the first three rows.
// Uses only the controller's own model: measured q, q̇ in, torque out.
#include "model/rigid_body_model.h"
#include "strategies/null_space.h"

namespace lwr {

struct TaskReference {
  Vec3 p_m = Vec3::Zero();
  Vec3 pd_m_per_s = Vec3::Zero();
  Vec3 pdd_m_per_s2 = Vec3::Zero();
  Vec3 phi_rad = Vec3::Zero();  // φ_d, φ̇_d, φ̈_d: ZYX angles of R_d R_0ᵀ
  Vec3 phid_rad_per_s = Vec3::Zero();
  Vec3 phidd_rad_per_s2 = Vec3::Zero();
};

enum class TaskSpace { Full, PositionOnly };

class CartesianInverseDynamics {
 public:
  CartesianInverseDynamics(const Model& model, const Mat3& R0, double Kp_per_s2, double Kd_per_s);

  // The task pose, Jacobians and errors at the state of `terms`
  // (computeAllTerms at q, q̇). Call once per tick before torque().
  void updateTask(const Data& terms, const Vec7& qd, const TaskReference& ref);

  // Eq. (20) for τ0 (N·m) on the full or the position-only task.
  Vec7 torque(const Data& terms, const Vec7& tau0, TaskSpace task = TaskSpace::Full,
              NullProjector projector = NullProjector::Dynamic) const;

  // The task pose x, its reference x_d, e = x_d − x, ė (m, rad); J_A, J̇_A q̇.
  const Vec6& x() const { return x_; }
  const Vec6& xDesired() const { return x_d_; }
  const Vec6& error() const { return e_; }
  const Vec6& errorRate() const { return ed_; }
  const Mat6x7& analyticalJacobian() const { return J_; }
  // ẍ_d of the reference and J̇_A q̇, the other terms of eq. (21); the gains K_P, K_D.
  const Vec6& xddDesired() const { return xdd_d_; }
  const Vec6& analyticalJdotQd() const { return Jdot_qd_; }
  double Kp() const { return Kp_; }
  double Kd() const { return Kd_; }
  // The Cholesky factor of the M that updateTask was given: one factorisation
  // per tick for the task torque (eq. 18) and whoever else needs M⁻¹ then
  // (the monitor's dynamic thresholds).
  const Eigen::LLT<Mat7>& massFactor() const { return M_llt_; }

 private:
  template <int m>
  Vec7 taskTorque(const Data& terms, const Vec7& tau0, NullProjector projector) const;

  const Model& model_;
  Mat3 R0_;
  double Kp_, Kd_;
  Eigen::LLT<Mat7> M_llt_;
  Mat6x7 J_ = Mat6x7::Zero();
  Vec6 Jdot_qd_ = Vec6::Zero(), x_ = Vec6::Zero(), x_d_ = Vec6::Zero(), e_ = Vec6::Zero(), ed_ = Vec6::Zero(),
       xdd_d_ = Vec6::Zero();
};

}  // namespace lwr
