#pragma once
// The generalized-momentum residual, De Luca & Ferrajoli 2008, eq. (7):
//   r = K_I [ p − ∫ (τ + Cᵀq̇ − g − f + r) ds ],  p = M(q) q̇,
// whose dynamics is ṙ = K_I (τ_K − r) (eq. 8): a first-order filter of the
// joint torque the collision causes, from q, q̇ and the applied torque alone.
//
// Discrete form, one controller tick Δt, τ_{k−1} the torque applied (after
// saturation, held) over [t_{k−1}, t_k):
//   τ̂_k = (p_k − p_{k−1} − Δt τ_{k−1} − Q_k(β)) / Δt,   β = Cᵀq̇ − g − f,
// Q_k(β) = Δt β_{k−1} (rectangle) or Δt (β_{k−1} + β_k)/2 (trapezoid); then
//   explicit  r_k = r_{k−1} + K_IΔt (τ̂_k − r_{k−1})     (stable for K_IΔt < 2),
//   implicit  r_k = (r_{k−1} + K_IΔt τ̂_k) / (1 + K_IΔt),
//   exact     r_k = e^{−K_IΔt} r_{k−1} + (1 − e^{−K_IΔt}) τ̂_k.
// The first update only stores p_0 and β_0 (r_0 = 0), so an initial momentum
// p(0) ≠ 0 is subtracted (the paper's footnote 2).
#include <string>

#include "model/types.h"
#include "strategies/observer_config.h"

namespace lwr {

enum class ObserverQuadrature { Rectangle, Trapezoid };
enum class ObserverFilter { Explicit, Implicit, Exact };

ObserverQuadrature parseObserverQuadrature(const std::string& name);  // "rectangle" | "trapezoid"
ObserverFilter parseObserverFilter(const std::string& name);          // "explicit" | "implicit" | "exact"

class MomentumObserver {
 public:
  // Throws std::invalid_argument for K_I <= 0, dt <= 0, or the explicit form
  // with K_I Δt >= 2 (unstable).
  // The observer section of the scenario (K_I, quadrature, filter; its
  // friction_scale is the simulator's business) and the control period.
  MomentumObserver(const ObserverConfig& config, double dt_s);
  MomentumObserver(const Vec7& K_I_per_s, double dt_s, ObserverQuadrature quadrature = ObserverQuadrature::Trapezoid,
                   ObserverFilter filter = ObserverFilter::Exact);

  // One tick: M, Cᵀq̇, g of the controller's model at (q_k, q̇_k), the
  // measured q̇_k, the torque applied over the previous tick, and the friction
  // model f(q_k, q̇_k) (zero by default). Returns r_k (N·m).
  const Vec7& update(const Mat7& M, const Vec7& CTqd, const Vec7& g, const Vec7& qd, const Vec7& tau_applied_prev,
                     const Vec7& friction = Vec7::Zero());

  const Vec7& residual() const { return r_; }

 private:
  Vec7 K_I_;
  double dt_;
  ObserverQuadrature quadrature_;
  ObserverFilter filter_;
  Vec7 decay_, gain_;  // per-joint filter coefficients: r_k = decay ∘ r_{k−1} + gain ∘ τ̂_k
  bool started_ = false;
  Vec7 p_prev_ = Vec7::Zero(), beta_prev_ = Vec7::Zero(), r_ = Vec7::Zero();
};

}  // namespace lwr
