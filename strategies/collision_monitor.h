#pragma once
// Collision detection and the reaction mode, De Luca & Ferrajoli 2008:
//   CD = max_j |r_j| / r_low,j(t)   (eq. 23),   r_CD = max_j |r_j|   (eq. 25),
// with the thresholds following the motion (docs/design.md sec. 5):
//   r_low,j(t) = r0,j + a_j |q̇_j| + b_j |q̈_ref,j| + c_j |τ_model,j|,
// r0 = r_low_scale · r_low; a, b, c = monitor.r_low_qd, r_low_qdd, r_low_tau
// (all 0 by default: the constant thresholds). Detection (CD > 1) goes
// through the spike rejection of model/spike_filter.h: m = monitor.spike_ticks
// consecutive ticks above the thresholds, or the median of the last m
// residuals above them (monitor.spike_filter); r_relax and r_abort compare
// r_CD at every tick, without that filter, and CD is recorded unfiltered.
// Modes (docs/design.md sec. 5): reacting while CD > 1; relaxed while r_CD > r_relax
// (and, with a hysteresis band b, until r_CD falls below r_relax − b);
// aborted once r_CD > r_abort (latched). r_relax and r_abort are optional
// (0 = none). Every mode change is reported (lastChange) with the time, the
// joint that triggered it (1..7) and its |r_j|; the simulator turns it into a
// run event (experiments/sim/recorder.cpp).
#include <optional>

#include "model/mode.h"
#include "model/spike_filter.h"
#include "model/types.h"
#include "strategies/monitor_config.h"

namespace lwr {

// The monitor entered `mode` at t_s, decided by joint `joint` (1..7) whose
// |r_j| was `value` (N*m; r_CD for relaxed and aborted).
struct ModeChange {
  double t_s = 0.0;
  Mode mode = Mode::Tracking;
  int joint = 0;
  double value = 0.0;
};

// The constant part r0 of the thresholds, eq. (23): r_low_scale · r_low.
inline Vec7 detectionThresholds(const MonitorConfig& monitor) { return monitor.r_low_scale * monitor.r_low; }

// What the dynamic thresholds follow, all of them controller quantities at
// tick k: the measured q̇, and the torque τ the controller commanded over the
// previous tick (the one the observer sees) with the joint acceleration its
// model predicts for it, q̈_ref = M̂⁻¹(τ − Ĉ q̇ − ĝ), so that τ_model =
// M̂ q̈_ref + Ĉ q̇ + ĝ = τ.
struct ThresholdInputs {
  Vec7 qd = Vec7::Zero();         // rad/s
  Vec7 qdd_ref = Vec7::Zero();    // rad/s^2
  Vec7 tau_model = Vec7::Zero();  // N*m
};

// r_low,j(t) of the formula above for the monitor section `monitor`.
Vec7 dynamicThresholds(const MonitorConfig& monitor, const ThresholdInputs& in);

class CollisionMonitor {
 public:
  // The monitor section of the scenario (docs/options.md); detection uses
  // detectionThresholds(config). Throws std::invalid_argument naming the
  // option: r_low <= 0, r_relax set but <= max r_low, r_abort set but <=
  // r_relax (when set), band < 0, a coefficient < 0, spike_ticks < 1 (or
  // even with the median filter), an unknown spike_filter.
  explicit CollisionMonitor(const MonitorConfig& config);

  // One tick: the new mode; lastChange() tells whether this tick changed it.
  // `in` feeds the dynamic thresholds (unused when they are static).
  Mode update(double t_s, const Vec7& r, const ThresholdInputs& in = ThresholdInputs{});
  // Whether the thresholds follow the motion (some coefficient > 0); the
  // caller may skip computing ThresholdInputs otherwise.
  bool dynamic() const { return dynamic_; }

  Mode mode() const { return mode_; }
  // The change made by the last update(), none when the mode stayed.
  const std::optional<ModeChange>& lastChange() const { return last_change_; }
  double CD() const { return CD_; }
  double rCD() const { return r_CD_; }
  // The thresholds r_low,j(t) of the last update (N*m).
  const Vec7& thresholds() const { return r_low_t_; }
  // The detection test of eq. (23) after spike rejection (model/spike_filter.h):
  // the one test of detection the strategies use.
  bool detecting() const { return detecting_; }
  bool detected() const { return detected_; }  // detecting() at least once

 private:
  MonitorConfig config_;
  Vec7 r_low_;    // detectionThresholds(config_)
  Vec7 r_low_t_;  // the thresholds of this tick
  bool dynamic_ = false;
  Mode mode_ = Mode::Tracking;
  double CD_ = 0.0, r_CD_ = 0.0;
  SpikeFilter spikes_;
  bool detecting_ = false;
  bool detected_ = false;
  std::optional<ModeChange> last_change_;
};

}  // namespace lwr
