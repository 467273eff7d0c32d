#pragma once
// `none`: the Cartesian controller only, eqs. (20)-(22) with τ0 = −K_V0 q̇.
#include "strategies/strategy.h"

namespace lwr {

class NoneStrategy : public Strategy {
 public:
  using Strategy::Strategy;
  Vec7 torque(const ControlInput& in) override {
    return controller_.torque(in.terms, dampingTorque(in), TaskSpace::Full, projector_);
  }
  Mode mode(const ControlInput&) const override { return Mode::Tracking; }
};

}  // namespace lwr
