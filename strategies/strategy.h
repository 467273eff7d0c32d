#pragma once
// One interface for the collision strategies (docs/design.md sec. 5). A strategy
// sees what a real controller sees: the measured state, the reference, the
// residual r and the monitor's verdict, and the controller's model terms of
// this tick (computeAllTerms at q, q̇). One class a file:
//   none       eqs. (20)-(22), τ0 = −K_V0 q̇, collisions ignored
//   reflex     on detection τ = g + K_R r − K_V,reflex q̇, task abandoned (eq. 9 + damping)
//   nullspace  eq. (20) with τ0 of eq. (24), projected by I − Jᵀ H_M
//   relax      eq. (26): full task, position-only task above r_relax, K_R r − K_V q̇ + g above r_abort
//   stop       on detection brake with joint damping K_V and hold gravity
//   retract    on detection move the estimated contact point along the estimated
//              force (away from the obstacle), an admittance through J_c; then brake
// strategy.react_to accidental: a contact the pipeline classifies intentional
// is no detection to the strategy (ControlInput::detecting, docs/pipeline.md).
#include <cmath>
#include <memory>
#include <string>

#include "model/rigid_body_model.h"
#include "strategies/cartesian_controller.h"
#include "strategies/collision_monitor.h"
#include "strategies/collision_pipeline.h"
#include "strategies/control_config.h"
#include "strategies/null_space.h"
#include "strategies/strategy_config.h"

namespace lwr {

struct ControlInput {
  double t_s;
  const Vec7& q;
  const Vec7& qd;
  const Vec7& r;              // momentum residual, eq. (7)
  const CollisionMonitor& monitor;
  const Data& terms;          // M, g, C q̇, Cᵀq̇, J, J̇ q̇ at (q, q̇)
  const PipelineEstimate* estimate = nullptr;  // the collision pipeline's of this tick; nullptr: none
  // strategy.react_to accidental and the contact is not classified accidental:
  // the strategy treats the tick as undetected.
  bool suppressed = false;

  // The detection the strategy reacts to: the monitor's (after spike rejection), unless suppressed.
  bool detecting() const { return monitor.detecting() && !suppressed; }
  // The monitor's mode, reacting shown as tracking when suppressed (relaxed
  // and aborted are force limits, not verdicts on the contact, and stay).
  Mode monitorMode() const {
    const Mode m = monitor.mode();
    return suppressed && m == Mode::Reacting ? Mode::Tracking : m;
  }
};

class Strategy {
 public:
  // `controller` has had updateTask() for this tick.
  // The strategy section (gains K_R0, K_R, K_V, K_V_reflex, the projector,
  // the excitation) and the null-space damping K_V0 of the control section.
  Strategy(const CartesianInverseDynamics& controller, const StrategyConfig& config, const Vec7& K_V0)
      : controller_(controller),
        config_(config),
        K_V0_(K_V0),
        projector_(parseNullProjector(config.null_projector)) {}
  virtual ~Strategy() = default;
  // τ_cmd before saturation (N·m).
  virtual Vec7 torque(const ControlInput& in) = 0;
  // The mode to record (docs/schema.md): the monitor's, or the strategy's own latch.
  virtual Mode mode(const ControlInput& in) const { return in.monitorMode(); }

 protected:
  // τ0 = −K_V0 q̇ (eq. 24 without collision), plus the optional excitation.
  Vec7 dampingTorque(const ControlInput& in) const {
    Vec7 tau0 = -K_V0_.cwiseProduct(in.qd);
    if (config_.excitation != 0.0)
      for (int j = 0; j < kNumJoints; ++j)
        tau0[j] += config_.excitation * std::sin(2.0 * M_PI * config_.excitation_frequency * in.t_s + j);
    return tau0;
  }
  // Eq. (24): τ0 = K_R0 r − K_V0 q̇ while CD > 1, else −K_V0 q̇.
  Vec7 nullSpaceTorque(const ControlInput& in) const {
    Vec7 tau0 = dampingTorque(in);
    if (in.detecting()) tau0 += config_.K_R0.cwiseProduct(in.r);
    return tau0;
  }
  const CartesianInverseDynamics& controller_;
  StrategyConfig config_;
  Vec7 K_V0_;                // N·m·s/rad, eq. (24)
  NullProjector projector_;  // of config_.null_projector
};

// By config.kind: none | reflex | nullspace | relax | stop | retract (std::invalid_argument
// otherwise), with the control section's K_V0.
std::unique_ptr<Strategy> makeStrategy(const StrategyConfig& config, const ControlConfig& control,
                                       const CartesianInverseDynamics& controller);

}  // namespace lwr
