#pragma once
// Joint friction f(q̇) of the paper's eq. (1): viscous plus smooth Coulomb,
//   f_j = F_v,j q̇_j + F_c,j tanh(q̇_j / ε),
// the tanh a smooth stand-in for sign(q̇) (ε the speed over which it turns).
// Used by the plant (as a dissipative generalized force −f) and, when a
// controller compensates it, by the observer's f hook (eq. 7).
#include <cmath>

#include "model/types.h"

namespace lwr {

struct JointFriction {
  Vec7 viscous_Nms_per_rad = Vec7::Zero();
  Vec7 coulomb_Nm = Vec7::Zero();
  double smoothing_rad_per_s = 0.01;  // ε

  bool isZero() const { return viscous_Nms_per_rad.isZero() && coulomb_Nm.isZero(); }
  // f(q̇) (N·m): the torque friction takes from the joints.
  Vec7 torque(const Vec7& qd) const {
    Vec7 f;
    for (int j = 0; j < kNumJoints; ++j)
      f[j] = viscous_Nms_per_rad[j] * qd[j] + coulomb_Nm[j] * std::tanh(qd[j] / smoothing_rad_per_s);
    return f;
  }
};

}  // namespace lwr
