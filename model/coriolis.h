#pragma once
// Coriolis/centrifugal terms for the momentum observer, the "modified
// Newton-Euler" of De Luca & Ferrajoli, "A modified Newton-Euler method for
// dynamic computations in robot fault detection and control", ICRA 2009,
// and the conclusion of their IROS 2008 paper.
//
// Factorisation used (spatial, any common frame; J_k body Jacobian,
// v_k = J_k q̇, I_k link inertia):
//   C(q, q̇) = Σ_k J_kᵀ [ I_k J̇_k + (v_k ×*) I_k J_k ].
// Since (v×*)ᵀ = -(v×) and İ_k = v_k×* I_k - I_k v_k×, C + Cᵀ = Ṁ, so
// Ṁ - 2C is skew-symmetric (the paper's eq. (2)). Whatever the
// factorisation, Cᵀq̇ = Ṁq̇ - Cq̇ = ∂T/∂q (T the kinetic energy) is unique:
//   (Cᵀq̇)_i = ṡ_iᵀ Σ_{j ∈ subtree(i)} I_j v_j,   ṡ_i = v_i × s_i,
// which costs one velocity pass and one momentum pass, about half an RNEA.
// The reflected rotor inertias are constant and add nothing to either term.
#include "model/rigid_body_model.h"

namespace lwr {

// Two-velocity kernel: data.Cx = C(q, q̇) x (N·m). With x = q̇ it equals the
// RNEA's C(q, q̇) q̇.
const Vec7& coriolisTimesVector(const Model& model, Data& data, const Vec7& q, const Vec7& qd, const Vec7& x);

// O(n) recursion: data.CTqd = Cᵀ(q, q̇) q̇ (N·m), the dynamic term of the
// residual, eq. (7). It updates data.R for joints 2..7 only (joint 1 does not
// enter T), so a *GivenTransforms call must not follow it without
// updateJointTransforms.
const Vec7& coriolisTransposeTimesVelocity(const Model& model, Data& data, const Vec7& q, const Vec7& qd);

// Kinetic energy T = ½ q̇ᵀ M(q) q̇ (J), by one velocity pass; includes the rotors.
double kineticEnergy(const Model& model, Data& data, const Vec7& q, const Vec7& qd);

}  // namespace lwr
