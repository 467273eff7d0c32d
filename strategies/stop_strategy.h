#pragma once
// `stop` (a common baseline): the Cartesian controller until detection, then
// for good τ = g − K_V q̇: brake to rest with joint damping, hold gravity.
#include "strategies/strategy.h"

namespace lwr {

class StopStrategy : public Strategy {
 public:
  using Strategy::Strategy;
  Vec7 torque(const ControlInput& in) override {
    if (in.detecting()) stopped_ = true;
    if (!stopped_)
      return controller_.torque(in.terms, dampingTorque(in), TaskSpace::Full, projector_);
    return in.terms.g - config_.K_V.cwiseProduct(in.qd);
  }
  Mode mode(const ControlInput&) const override { return stopped_ ? Mode::Stopped : Mode::Tracking; }

 private:
  bool stopped_ = false;
};

}  // namespace lwr
