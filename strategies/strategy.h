#pragma once
// One interface for the collision strategies (design.md sec. 4). A strategy
// sees what a real controller sees: the measured state, the reference, the
// residual r and the monitor's verdict, and the controller's model terms of
// this tick (computeAllTerms at q, q̇). One class a file:
//   none       eqs. (20)-(22), τ0 = −K_V0 q̇, collisions ignored
//   reflex     on detection τ = g + K_R r − K_V,reflex q̇, task abandoned (eq. 9 + damping)
//   nullspace  eq. (20) with τ0 of eq. (24), projected by I − Jᵀ H_M
//   relax      eq. (26): full task, position-only task above r_relax, K_R r − K_V q̇ + g above r_abort
//   stop       on detection brake with joint damping K_V and hold gravity
#include <cmath>
#include <memory>
#include <string>

#include "model/rigid_body_model.h"
#include "strategies/cartesian_controller.h"
#include "strategies/collision_monitor.h"

namespace lwr {

struct StrategyGains {
  Vec7 K_V0 = (Vec7() << 25.0, 20.0, 15.0, 10.0, 7.5, 6.5, 5.0).finished();  // N·m·s/rad, eq. (24)
  Vec7 K_R0 = Vec7::Constant(50.0);       // 1, eq. (24)
  Vec7 K_R = Vec7::Constant(150.0);       // 1, eq. (26) and the reflex
  Vec7 K_V = 2.0 * K_V0;                  // N·m·s/rad, eq. (26)
  Vec7 K_V_reflex = 2.0 * K_V0;           // N·m·s/rad; 0 is the literal eq. (9)
  NullProjector projector = NullProjector::Dynamic;
  // A scripted self-motion excitation added to τ0: A sin(2π f t + j) on joint
  // j (0-based), to see what dynamic consistency buys. 0 by default.
  double excitation_amplitude_Nm = 0.0;
  double excitation_frequency_Hz = 2.0;
};

struct ControlInput {
  double t_s;
  const Vec7& q;
  const Vec7& qd;
  const Vec7& r;              // momentum residual, eq. (7)
  const CollisionMonitor& monitor;
  const Data& terms;          // M, g, C q̇, Cᵀq̇, J, J̇ q̇ at (q, q̇)
};

class Strategy {
 public:
  // `controller` has had updateTask() for this tick.
  Strategy(const CartesianInverseDynamics& controller, const StrategyGains& gains)
      : controller_(controller), gains_(gains) {}
  virtual ~Strategy() = default;
  virtual std::string name() const = 0;
  // τ_cmd before saturation (N·m).
  virtual Vec7 torque(const ControlInput& in) = 0;
  // The mode to record (design.md sec. 7): the monitor's, or the strategy's own latch.
  virtual Mode mode(const ControlInput& in) const { return in.monitor.mode(); }

 protected:
  // τ0 = −K_V0 q̇ (eq. 24 without collision), plus the optional excitation.
  Vec7 dampingTorque(const ControlInput& in) const {
    Vec7 tau0 = -gains_.K_V0.cwiseProduct(in.qd);
    if (gains_.excitation_amplitude_Nm != 0.0)
      for (int j = 0; j < kNumJoints; ++j)
        tau0[j] += gains_.excitation_amplitude_Nm * std::sin(2.0 * M_PI * gains_.excitation_frequency_Hz * in.t_s + j);
    return tau0;
  }
  // Eq. (24): τ0 = K_R0 r − K_V0 q̇ while CD > 1, else −K_V0 q̇.
  Vec7 nullSpaceTorque(const ControlInput& in) const {
    Vec7 tau0 = dampingTorque(in);
    if (in.monitor.CD() > 1.0) tau0 += gains_.K_R0.cwiseProduct(in.r);
    return tau0;
  }
  const CartesianInverseDynamics& controller_;
  StrategyGains gains_;
};

// By name: none | reflex | nullspace | relax | stop (std::invalid_argument otherwise).
std::unique_ptr<Strategy> makeStrategy(const std::string& name, const CartesianInverseDynamics& controller,
                                       const StrategyGains& gains);

}  // namespace lwr
