#pragma once
// The paper's task coordinates (sec. V, m = 6): flange position and Euler
// angles. Orientation is φ = ZYX angles of R R_0ᵀ, R_0 the desired (constant)
// orientation: R R_0ᵀ = Rz(φ1) Ry(φ2) Rx(φ3), so φ = 0 on the nominal path and
// the representation singularity (φ2 = ±90°) is far from it (docs/design.md sec. 6).
// Analytical Jacobian J_A = [J_v; T(φ)⁻¹ J_ω] with ω = T(φ) φ̇ (Siciliano et
// al. 2009, eq. (3.64)), and J̇_A q̇ including the Euler-rate term.
#include "model/rigid_body_model.h"

namespace lwr {

// ZYX Euler angles (rad) of a rotation: R = Rz(φ1) Ry(φ2) Rx(φ3), φ1, φ3 in
// (-π, π], φ2 in [-π/2, π/2].
Vec3 eulerZYX(const Mat3& R);

// T(φ) with ω = T(φ) φ̇ for ZYX angles.
Mat3 eulerZYXRateMatrix(const Vec3& phi);
// Ṫ(φ, φ̇), so that ω̇ = T φ̈ + Ṫ φ̇.
Mat3 eulerZYXRateMatrixDot(const Vec3& phi, const Vec3& phid);

// From the geometric Jacobian J = [J_v; J_ω] and bias J̇q̇ to the analytical
// ones at Euler angles φ: J_A = [J_v; T⁻¹ J_ω] and
// J̇_A q̇ = [J̇_v q̇; T⁻¹ (J̇_ω q̇ − Ṫ(φ, φ̇) φ̇)], φ̇ = T⁻¹ J_ω q̇.
void geometricToAnalytical(const Vec3& phi, const Mat6x7& J, const Vec6& Jdot_qd, const Vec7& qd, Mat6x7& JA,
                           Vec6& JAdot_qd);

// Task coordinates x = (p, φ) of the flange relative to R_0.
Vec6 taskPose(const Model& model, Data& data, const Vec7& q, const Mat3& R0);

// Analytical Jacobian of x; singular where cos φ2 = 0.
Mat6x7 analyticalJacobian(const Model& model, Data& data, const Vec7& q, const Mat3& R0);

// J̇_A(q, q̇) q̇ = ẍ at q̈ = 0.
Vec6 analyticalJacobianDotTimesVelocity(const Model& model, Data& data, const Vec7& q, const Vec7& qd,
                                        const Mat3& R0);

}  // namespace lwr
