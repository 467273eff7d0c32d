#pragma once
// Recursive Newton-Euler inverse dynamics, Luh, Walker & Paul (1980), in the
// body-local spatial form of Featherstone (2008), algorithm 5.1:
//   τ = M(q) q̈ + C(q, q̇) q̇ + g(q),   M including the reflected rotor
// inertias B (the paper's eq. (1), friction f = 0).
#include "model/rigid_body_model.h"

namespace lwr {

// Returns data.tau (N·m) for q (rad), q̇ (rad/s), q̈ (rad/s²).
const Vec7& rnea(const Model& model, Data& data, const Vec7& q, const Vec7& qd, const Vec7& qdd);

}  // namespace lwr
