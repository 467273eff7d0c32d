#pragma once
// `retract` (docs/pipeline.md, "Retract"): a reaction that uses the collision
// pipeline's estimates. The Cartesian controller until detection; then, while
// detecting with an estimate (isolated link k, contact point p̂, force F̂ on
// the robot), an admittance at the contact point through its Jacobian J_c:
//   v_d = F̂ / D, scaled down to |v_d| <= v_max      (D = strategy.retract_damping,
//                                                     v_max = strategy.retract_speed)
//   τ = g + J_cᵀ K_c (v_d − J_c q̇) − K_V0 q̇         (K_c = strategy.retract_gain)
// F̂ is the obstacle's force on the robot, so v_d points out of the obstacle:
// the point retreats along the force the robot exerts, reversed (−F̂ in the
// robot-on-obstacle convention of the survey). Once detection ends, or while
// it lasts without an estimate, it brakes for good like `stop`:
// τ = g − K_V q̇ (the task is abandoned).
#include <algorithm>

#include "model/jacobian.h"
#include "strategies/strategy.h"

namespace lwr {

class RetractStrategy : public Strategy {
 public:
  using Strategy::Strategy;
  Vec7 torque(const ControlInput& in) override {
    const bool detecting = in.detecting();
    if (detecting) triggered_ = true;
    if (!triggered_) return controller_.torque(in.terms, dampingTorque(in), TaskSpace::Full, projector_);
    retracting_ = detecting && in.estimate && in.estimate->link > 0 && !braking_;
    if (!retracting_) {
      braking_ = true;  // the contact is over (or unseen): stop where the arm is
      return in.terms.g - config_.K_V.cwiseProduct(in.qd);
    }
    const PipelineEstimate& e = *in.estimate;
    const Mat3x7 J = linkPointJacobian(in.terms, e.link - 1, e.point_m);
    Vec3 v_d = e.force_N / config_.retract_damping;
    const double speed = v_d.norm();
    if (speed > config_.retract_speed) v_d *= config_.retract_speed / speed;
    const Vec3 f = config_.retract_gain * (v_d - J * in.qd);
    return in.terms.g + J.transpose() * f - K_V0_.cwiseProduct(in.qd);
  }
  Mode mode(const ControlInput&) const override {
    return retracting_ ? Mode::Reacting : braking_ ? Mode::Stopped : Mode::Tracking;
  }

 private:
  bool triggered_ = false;   // detected once
  bool retracting_ = false;  // this tick
  bool braking_ = false;     // latched once retracting ends
};

}  // namespace lwr
