#pragma once
// `nullspace`: eq. (20) with the reaction of eq. (24) in the dynamic null
// space of the full task: the end effector keeps tracking.
#include "strategies/strategy.h"

namespace lwr {

class NullspaceStrategy : public Strategy {
 public:
  using Strategy::Strategy;
  Vec7 torque(const ControlInput& in) override {
    return controller_.torque(in.terms, nullSpaceTorque(in), TaskSpace::Full, projector_);
  }
  Mode mode(const ControlInput& in) const override {
    return in.detecting() ? Mode::Reacting : Mode::Tracking;
  }
};

}  // namespace lwr
