#include "strategies/collision_monitor.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lwr {

CollisionMonitor::CollisionMonitor(const MonitorConfig& c) : config_(c), r_low_(detectionThresholds(c)) {
  if (!(r_low_.minCoeff() > 0.0)) throw std::invalid_argument("monitor.r_low: every joint's must be > 0 N*m");
  const double low = r_low_.maxCoeff();
  if (c.r_relax < 0.0 || (c.r_relax > 0.0 && !(c.r_relax > low)))
    throw std::invalid_argument("monitor.r_relax: " + std::to_string(c.r_relax) +
                                " N*m; allowed: 0 (none) or > max monitor.r_low = " + std::to_string(low) + " N*m");
  const double floor = c.r_relax > 0.0 ? c.r_relax : low;
  if (c.r_abort < 0.0 || (c.r_abort > 0.0 && !(c.r_abort > floor)))
    throw std::invalid_argument("monitor.r_abort: " + std::to_string(c.r_abort) +
                                " N*m; allowed: 0 (none) or > monitor.r_relax (or max monitor.r_low) = " +
                                std::to_string(floor) + " N*m");
  if (!(c.relax_hysteresis >= 0.0)) throw std::invalid_argument("monitor.relax_hysteresis: must be >= 0 N*m");
}

Mode CollisionMonitor::update(double t_s, const Vec7& r) {
  int j_cd = 0, j_rcd = 0;
  CD_ = (r.cwiseAbs().cwiseQuotient(r_low_)).maxCoeff(&j_cd);  // eq. (23)
  r_CD_ = r.cwiseAbs().maxCoeff(&j_rcd);                       // eq. (25)
  if (detecting()) detected_ = true;
  Mode next;
  int joint = j_cd;
  double value = std::abs(r[j_cd]);
  if (mode_ == Mode::Aborted) {
    next = Mode::Aborted;
  } else if (config_.r_abort > 0.0 && r_CD_ > config_.r_abort) {
    next = Mode::Aborted;
    joint = j_rcd;
    value = r_CD_;
  } else if (config_.r_relax > 0.0 &&
             (r_CD_ > config_.r_relax || (mode_ == Mode::Relaxed && r_CD_ > config_.r_relax - config_.relax_hysteresis))) {
    next = Mode::Relaxed;
    joint = j_rcd;
    value = r_CD_;
  } else if (detecting()) {
    next = Mode::Reacting;
  } else {
    next = Mode::Tracking;
  }
  last_change_.reset();
  if (next != mode_) last_change_ = ModeChange{t_s, next, joint + 1, value};
  mode_ = next;
  return mode_;
}

}  // namespace lwr
