#pragma once
// Everything one controller tick needs, sharing the joint transforms, the
// forward kinematics and the velocity pass (cf. Pinocchio's computeAllTerms):
//   data.M     = M(q) incl. rotors (CRBA),      data.g   = g(q),
//   data.Cqd   = C(q, q̇) q̇,                     data.CTqd = Cᵀ(q, q̇) q̇ (O(n)),
//   data.J     = J_geo(q) of the flange,         data.Jdot_qd = J̇_geo q̇,
// with the same definitions (and results, to rounding) as crba, computeGravity,
// coriolisTimesVector, coriolisTransposeTimesVelocity, flangeJacobian and
// flangeJacobianDotTimesVelocity. data.oMj holds the forward kinematics.
#include "model/rigid_body_model.h"

namespace lwr {

void computeAllTerms(const Model& model, Data& data, const Vec7& q, const Vec7& qd);

}  // namespace lwr
