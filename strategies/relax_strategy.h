#pragma once
// `relax`: eq. (26). The full task with the null-space reaction (24) while
// r_CD <= r_relax; the position-only task (m_r = 3, J_rel, Λ_rel, H_M,rel)
// while r_relax < r_CD <= r_abort; τ = K_R r − K_V q̇ + g once r_CD > r_abort
// (latched by the monitor).
#include "strategies/strategy.h"

namespace lwr {

class RelaxStrategy : public Strategy {
 public:
  using Strategy::Strategy;
  Vec7 torque(const ControlInput& in) override {
    switch (in.monitorMode()) {
      case Mode::Aborted:
        return config_.K_R.cwiseProduct(in.r) - config_.K_V.cwiseProduct(in.qd) + in.terms.g;
      case Mode::Relaxed:
        return controller_.torque(in.terms, nullSpaceTorque(in), TaskSpace::PositionOnly, projector_);
      default:
        return controller_.torque(in.terms, nullSpaceTorque(in), TaskSpace::Full, projector_);
    }
  }
};

}  // namespace lwr
