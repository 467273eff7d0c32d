#pragma once
// Cartesian inverse-dynamics control with dynamically consistent null-space
// torques, De Luca & Ferrajoli 2008, eqs. (18)-(22):
//   τ = Jᵀ F_cart + g + (I − Jᵀ H_M) τ0,                         (20)
//   F_cart = Λ [ẍ_d + K_P e + K_D ė − J̇ q̇] + Λ J M⁻¹ C q̇,        (21)
//   Λ = (J M⁻¹ Jᵀ)⁻¹,  H_M = Λ J M⁻¹,                             (18)
// so that, without external forces, ë + K_D ė + K_P e = 0 (22) whatever τ0.
// J is the analytical Jacobian of x = (p, φ), φ = ZYX angles of R R_0ᵀ
// (model/task_pose.h); the reference orientation is constant (φ_d = 0).
// Uses only the controller's own model: measured q, q̇ in, torque out.
#include "model/rigid_body_model.h"

namespace lwr {

struct TaskReference {
  Vec3 p_m = Vec3::Zero();
  Vec3 pd_m_per_s = Vec3::Zero();
  Vec3 pdd_m_per_s2 = Vec3::Zero();
};

class CartesianInverseDynamics {
 public:
  CartesianInverseDynamics(const Model& model, const Mat3& R0, double Kp_per_s2, double Kd_per_s);

  // Eq. (20) for the given null-space torque τ0 (N·m).
  const Vec7& torque(const Vec7& q, const Vec7& qd, const TaskReference& ref, const Vec7& tau0);

  // After torque(): the task pose x, its reference x_d, e = x_d − x, ė (m, rad).
  const Vec6& x() const { return x_; }
  const Vec6& xDesired() const { return x_d_; }
  const Vec6& error() const { return e_; }
  const Vec6& errorRate() const { return ed_; }
  // The model terms of the last tick (M, g, C q̇, Cᵀq̇, ...), for an observer.
  const Data& modelData() const { return data_; }

 private:
  const Model& model_;
  Mat3 R0_;
  double Kp_, Kd_;
  Data data_;
  Vec6 x_, x_d_, e_, ed_;
  Vec7 tau_;
};

}  // namespace lwr
