#pragma once
// Joint friction f(q̇) of the paper's eq. (1): viscous plus smooth Coulomb,
//   f_j = F_v,j q̇_j + F_c,j tanh(q̇_j / ε),
// the tanh a smooth stand-in for sign(q̇) (ε the speed over which it turns).
// Used by the plant (as a dissipative generalized force −f) and, when a
// controller compensates it, by the observer's f hook (eq. 7).
#include <cmath>

#include "model/friction_config.h"
#include "model/types.h"

namespace lwr {

// The friction section of the scenario (docs/options.md): viscous F_v,
// coulomb F_c, smoothing ε.
inline bool isZeroFriction(const FrictionConfig& f) { return f.viscous.isZero() && f.coulomb.isZero(); }

// f(q̇) (N·m): the torque friction takes from the joints.
inline Vec7 frictionTorque(const FrictionConfig& c, const Vec7& qd) {
  Vec7 f;
  for (int j = 0; j < kNumJoints; ++j) f[j] = c.viscous[j] * qd[j] + c.coulomb[j] * std::tanh(qd[j] / c.smoothing);
  return f;
}

// The same law with F_v and F_c times `scale` (a controller's model of it).
inline FrictionConfig scaledFriction(const FrictionConfig& c, double scale) {
  FrictionConfig s = c;
  s.viscous = scale * c.viscous;
  s.coulomb = scale * c.coulomb;
  return s;
}

}  // namespace lwr
