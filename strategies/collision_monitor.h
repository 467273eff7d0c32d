#pragma once
// Collision detection and the reaction mode, De Luca & Ferrajoli 2008:
//   CD = max_j |r_j| / r_low,j   (eq. 23),   r_CD = max_j |r_j|   (eq. 25).
// Modes (docs/design.md sec. 5): reacting while CD > 1; relaxed while r_CD > r_relax
// (and, with a hysteresis band b, until r_CD falls below r_relax − b);
// aborted once r_CD > r_abort (latched). r_relax and r_abort are optional
// (0 = none). Every mode change is reported (lastChange) with the time, the
// joint that triggered it (1..7) and its |r_j|; the simulator turns it into a
// run event (experiments/sim/recorder.cpp).
#include <optional>

#include "model/mode.h"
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

// The thresholds the monitor and the metrics use, eq. (23): r_low_scale · r_low.
inline Vec7 detectionThresholds(const MonitorConfig& monitor) { return monitor.r_low_scale * monitor.r_low; }

class CollisionMonitor {
 public:
  // The monitor section of the scenario (docs/options.md); detection uses
  // detectionThresholds(config). Throws std::invalid_argument naming the
  // option: r_low <= 0, r_relax set but <= max r_low, r_abort set but <=
  // r_relax (when set), band < 0.
  explicit CollisionMonitor(const MonitorConfig& config);

  // One tick: the new mode; lastChange() tells whether this tick changed it.
  Mode update(double t_s, const Vec7& r);

  Mode mode() const { return mode_; }
  // The change made by the last update(), none when the mode stayed.
  const std::optional<ModeChange>& lastChange() const { return last_change_; }
  double CD() const { return CD_; }
  double rCD() const { return r_CD_; }
  // CD > 1 at this tick (eq. 23): the one test of detection the strategies use.
  bool detecting() const { return CD_ > 1.0; }
  bool detected() const { return detected_; }  // CD > 1 at least once

 private:
  MonitorConfig config_;
  Vec7 r_low_;  // detectionThresholds(config_)
  Mode mode_ = Mode::Tracking;
  double CD_ = 0.0, r_CD_ = 0.0;
  bool detected_ = false;
  std::optional<ModeChange> last_change_;
};

}  // namespace lwr
