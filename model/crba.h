#pragma once
// Composite-rigid-body algorithm for the joint-space inertia matrix, Walker &
// Orin (1982), Featherstone (2008) algorithm 6.2:
//   M(q) = Σ_k J_kᵀ I_k J_k + B,
// B = diag(reflected rotor inertias), as the paper's eq. (1) requires.
#include "model/rigid_body_model.h"

namespace lwr {

// Returns data.M (kg·m², symmetric, both triangles filled).
const Mat7& crba(const Model& model, Data& data, const Vec7& q);

// The same, reusing data.R from a previous updateJointTransforms at q.
const Mat7& crbaGivenTransforms(const Model& model, Data& data);

}  // namespace lwr
