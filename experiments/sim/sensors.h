#pragma once
// What the controller measures (all off by default): encoder
// quantisation of q (bits per turn), q̇ from filtered finite differences of the
// measured q (a real LWR has no velocity sensor), and additive Gaussian noise
// on q and on the torque the observer is told was applied. Seeded per run:
// the same seed gives the same run, bit for bit.
#include <cstdint>

#include "experiments/sim/sensors_config.h"
#include "model/types.h"

namespace lwr {

// The sensors section of the scenario (docs/options.md) measures nothing: the
// controller sees the true q, q̇ and torque.
inline bool idealSensors(const SensorsConfig& c) {
  return c.encoder_bits == 0 && c.velocity_filter == 0.0 && c.q_noise == 0.0 && c.tau_noise == 0.0;
}

// Quantises an angle to the grid of 2^bits steps per turn (round to nearest).
double quantizeAngle(double q_rad, int bits);

// First-order low-pass of backward differences, discretised exactly for a
// zero-order-hold input: v_k = a v_{k−1} + (1 − a)(q_k − q_{k−1})/Δt,
// a = exp(−2π f_c Δt). Its response to a ramp q = s t is s (1 − a^k).
class VelocityFilter {
 public:
  VelocityFilter(double cutoff_Hz, double dt_s);
  const Vec7& update(const Vec7& q);  // the first call only stores q (v = 0)
  double pole() const { return a_; }

 private:
  double a_, dt_;
  bool started_ = false;
  Vec7 q_prev_ = Vec7::Zero(), v_ = Vec7::Zero();
};

class Sensors {
 public:
  // The sensors section: encoder_bits, velocity_filter (Hz), q_noise (rad),
  // tau_noise (N·m), seed.
  Sensors(const SensorsConfig& config, double dt_s);
  // Measured q and q̇ from the true ones.
  void measure(const Vec7& q_true, const Vec7& qd_true, Vec7& q_meas, Vec7& qd_meas);
  // The applied torque as the observer sees it.
  Vec7 measuredTorque(const Vec7& tau_applied);

 private:
  double gaussian();  // Box-Muller on splitmix64: the same numbers on every platform
  SensorsConfig o_;
  VelocityFilter filter_;
  std::uint64_t state_;
};

}  // namespace lwr
