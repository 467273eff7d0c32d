#include "experiments/sim/sensors.h"

#include <cmath>
#include <stdexcept>

namespace lwr {

double quantizeAngle(double q_rad, int bits) {
  if (bits <= 0) return q_rad;
  const double step = 2.0 * M_PI / std::ldexp(1.0, bits);
  return step * std::round(q_rad / step);
}

VelocityFilter::VelocityFilter(double cutoff_Hz, double dt_s)
    : a_(cutoff_Hz > 0.0 ? std::exp(-2.0 * M_PI * cutoff_Hz * dt_s) : 0.0), dt_(dt_s) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("VelocityFilter: the tick must be > 0 s");
}

const Vec7& VelocityFilter::update(const Vec7& q) {
  if (started_) v_ = a_ * v_ + (1.0 - a_) * (q - q_prev_) / dt_;
  started_ = true;
  q_prev_ = q;
  return v_;
}

Sensors::Sensors(const SensorsConfig& config, double dt_s)
    : o_(config),
      filter_(config.velocity_filter, dt_s),
      state_(static_cast<std::uint64_t>(config.seed) * 0x9E3779B97F4A7C15ull + 1) {}

double Sensors::gaussian() {
  auto next = [this]() {  // splitmix64
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  const double u1 = (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(next() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void Sensors::measure(const Vec7& q_true, const Vec7& qd_true, Vec7& q_meas, Vec7& qd_meas) {
  for (int j = 0; j < kNumJoints; ++j) {
    const double noisy = o_.q_noise > 0.0 ? q_true[j] + o_.q_noise * gaussian() : q_true[j];
    q_meas[j] = quantizeAngle(noisy, o_.encoder_bits);
  }
  qd_meas = o_.velocity_filter > 0.0 ? filter_.update(q_meas) : qd_true;
}

Vec7 Sensors::measuredTorque(const Vec7& tau_applied) {
  if (o_.tau_noise <= 0.0) return tau_applied;
  Vec7 t = tau_applied;
  for (int j = 0; j < kNumJoints; ++j) t[j] += o_.tau_noise * gaussian();
  return t;
}

}  // namespace lwr
