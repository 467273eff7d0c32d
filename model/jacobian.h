#pragma once
// Geometric Jacobian of the flange and its bias acceleration J̇ q̇, in the
// world frame, rows [linear; angular] (the paper's V = (v, ω), eq. (4)).
// Siciliano et al. (2009), eq. (3.30); J̇ q̇ from the Newton-Euler forward
// pass with q̈ = 0 (Featherstone 2008, sec. 5.3, without gravity).
#include "model/rigid_body_model.h"

namespace lwr {

// data.J = J_geo(q) of the flange origin; also runs forwardKinematics.
const Mat6x7& flangeJacobian(const Model& model, Data& data, const Vec7& q);

// J̇_geo(q, q̇) q̇: classical acceleration of the flange origin and the
// angular acceleration of the flange when q̈ = 0. Also runs forwardKinematics.
Vec6 flangeJacobianDotTimesVelocity(const Model& model, Data& data, const Vec7& q, const Vec7& qd);

// Linear Jacobian of a point p (world) fixed on link k (0-based): column i is
// z_i × (p − o_i) for joints i <= k, zero beyond. Needs forwardKinematics.
// J_pᵀ F is the joint torque of a force F applied at p (eq. (4)).
Mat3x7 linkPointJacobian(const Data& data, int k, const Vec3& p_world);

// Building blocks for computeAllTerms: the Jacobian from data.oMj, and J̇q̇
// from data.oMj, data.vel and data.acc of a forward pass with q̈ = 0 and no
// gravity.
const Mat6x7& flangeJacobianGivenKinematics(const Model& model, Data& data);
Vec6 flangeBiasGivenMotion(const Model& model, const Data& data);

}  // namespace lwr
