#pragma once
// Damped least-squares inverse kinematics of the flange pose (position and
// orientation), used to place scenes (start configurations), not by the
// controller. Wampler, "Manipulator inverse kinematic solutions based on
// vector formulations and damped least-squares methods", IEEE TSMC 16 (1986).
// The seed picks the branch (elbow up/down, wrist flip); the redundancy is
// resolved by a pull towards the seed in the Jacobian's null space.
#include "model/rigid_body_model.h"

namespace lwr {

struct IkResult {
  Vec7 q = Vec7::Zero();
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;
  bool converged = false;
};

IkResult solveFlangePose(const Model& model, const Vec3& p_target_m, const Mat3& R_target, const Vec7& q_seed,
                         int max_iterations = 200, double tolerance = 1e-10);

}  // namespace lwr
