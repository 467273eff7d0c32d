#include "strategies/momentum_observer.h"

#include <cmath>
#include <stdexcept>

namespace lwr {

ObserverQuadrature parseObserverQuadrature(const std::string& name) {
  if (name == "rectangle") return ObserverQuadrature::Rectangle;
  if (name == "trapezoid") return ObserverQuadrature::Trapezoid;
  throw std::invalid_argument("observer.quadrature: '" + name + "' is not allowed; allowed: rectangle, trapezoid");
}

ObserverFilter parseObserverFilter(const std::string& name) {
  if (name == "explicit") return ObserverFilter::Explicit;
  if (name == "implicit") return ObserverFilter::Implicit;
  if (name == "exact") return ObserverFilter::Exact;
  throw std::invalid_argument("observer.filter: '" + name + "' is not allowed; allowed: explicit, implicit, exact");
}

MomentumObserver::MomentumObserver(const ObserverConfig& config, double dt_s)
    : MomentumObserver(config.K_I, dt_s, parseObserverQuadrature(config.quadrature), parseObserverFilter(config.filter)) {}

MomentumObserver::MomentumObserver(const Vec7& K_I_per_s, double dt_s, ObserverQuadrature quadrature,
                                   ObserverFilter filter)
    : K_I_(K_I_per_s), dt_(dt_s), quadrature_(quadrature), filter_(filter) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("MomentumObserver: the tick must be > 0 s");
  for (int j = 0; j < kNumJoints; ++j) {
    const double a = K_I_[j] * dt_;
    if (!(K_I_[j] > 0.0) || !std::isfinite(K_I_[j]))
      throw std::invalid_argument("observer.K_I: joint " + std::to_string(j + 1) + " must be > 0 1/s");
    switch (filter_) {
      case ObserverFilter::Explicit:
        if (a >= 2.0)
          throw std::invalid_argument("observer.K_I: joint " + std::to_string(j + 1) + ": K_I*dt = " +
                                      std::to_string(a) + " >= 2 makes the explicit filter unstable; allowed: < 2");
        decay_[j] = 1.0 - a;
        gain_[j] = a;
        break;
      case ObserverFilter::Implicit:
        decay_[j] = 1.0 / (1.0 + a);
        gain_[j] = a / (1.0 + a);
        break;
      case ObserverFilter::Exact:
        decay_[j] = std::exp(-a);
        gain_[j] = 1.0 - decay_[j];
        break;
    }
  }
}

const Vec7& MomentumObserver::update(const Mat7& M, const Vec7& CTqd, const Vec7& g, const Vec7& qd,
                                     const Vec7& tau_applied_prev, const Vec7& friction) {
  const Vec7 p = M * qd;
  const Vec7 beta = CTqd - g - friction;
  if (started_) {
    const Vec7 Q = quadrature_ == ObserverQuadrature::Rectangle ? Vec7(dt_ * beta_prev_)
                                                                : Vec7(0.5 * dt_ * (beta_prev_ + beta));
    const Vec7 tau_hat = (p - p_prev_ - dt_ * tau_applied_prev - Q) / dt_;
    r_ = decay_.cwiseProduct(r_) + gain_.cwiseProduct(tau_hat);
  }
  started_ = true;
  p_prev_ = p;
  beta_prev_ = beta;
  return r_;
}

}  // namespace lwr
