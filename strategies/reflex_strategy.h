#pragma once
// `reflex`: the Cartesian controller until detection (CD > 1), then for good
// τ = g + K_R r − K_V,reflex q̇ (eq. 9 with joint damping; K_V,reflex = 0 is
// the literal eq. 9, which coasts forever in a frictionless plant).
#include "strategies/strategy.h"

namespace lwr {

class ReflexStrategy : public Strategy {
 public:
  using Strategy::Strategy;
  Vec7 torque(const ControlInput& in) override {
    if (in.detecting()) triggered_ = true;
    if (!triggered_)
      return controller_.torque(in.terms, dampingTorque(in), TaskSpace::Full, projector_);
    return in.terms.g + config_.K_R.cwiseProduct(in.r) - config_.K_V_reflex.cwiseProduct(in.qd);  // eq. (9)
  }
  Mode mode(const ControlInput&) const override { return triggered_ ? Mode::Reacting : Mode::Tracking; }

 private:
  bool triggered_ = false;
};

}  // namespace lwr
