#pragma once
// What the controller measures (issue 8; all off by default): encoder
// quantisation of q (bits per turn), q̇ from filtered finite differences of the
// measured q (a real LWR has no velocity sensor), and additive Gaussian noise
// on q and on the torque the observer is told was applied. Seeded per run:
// the same seed gives the same run, bit for bit.
#include <cstdint>

#include "model/types.h"

namespace lwr {

struct SensorOptions {
  int encoder_bits = 0;                 // 0: ideal (no quantisation)
  double velocity_filter_Hz = 0.0;      // 0: the true q̇; else a first-order low-pass of differences
  double q_noise_rad = 0.0;             // standard deviation
  double tau_noise_Nm = 0.0;            // standard deviation, on the torque the observer sees
  std::uint64_t seed = 1;

  bool ideal() const {
    return encoder_bits == 0 && velocity_filter_Hz == 0.0 && q_noise_rad == 0.0 && tau_noise_Nm == 0.0;
  }
};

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
  Sensors(const SensorOptions& options, double dt_s);
  // Measured q and q̇ from the true ones.
  void measure(const Vec7& q_true, const Vec7& qd_true, Vec7& q_meas, Vec7& qd_meas);
  // The applied torque as the observer sees it.
  Vec7 measuredTorque(const Vec7& tau_applied);

 private:
  double gaussian();  // Box-Muller on splitmix64: the same numbers on every platform
  SensorOptions o_;
  VelocityFilter filter_;
  std::uint64_t state_;
};

}  // namespace lwr
