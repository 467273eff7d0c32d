#pragma once
// Gravity torques g(q) = ∂U/∂q: the Newton-Euler recursion with q̇ = q̈ = 0
// (only the base acceleration -a_g remains), Featherstone (2008) sec. 5.3.
#include "model/rigid_body_model.h"

namespace lwr {

// Returns data.g (N·m): the torque that holds the arm still at q.
const Vec7& computeGravity(const Model& model, Data& data, const Vec7& q);

}  // namespace lwr
