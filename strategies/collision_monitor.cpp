#include "strategies/collision_monitor.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lwr {

CollisionMonitor::CollisionMonitor(const MonitorThresholds& t) : th_(t) {
  if (!(t.r_low_Nm.minCoeff() > 0.0)) throw std::invalid_argument("monitor.r_low: every joint's must be > 0 N*m");
  const double low = t.r_low_Nm.maxCoeff();
  if (t.r_relax_Nm < 0.0 || (t.r_relax_Nm > 0.0 && !(t.r_relax_Nm > low)))
    throw std::invalid_argument("monitor.r_relax: " + std::to_string(t.r_relax_Nm) +
                                " N*m; allowed: 0 (none) or > max monitor.r_low = " + std::to_string(low) + " N*m");
  const double floor = t.r_relax_Nm > 0.0 ? t.r_relax_Nm : low;
  if (t.r_abort_Nm < 0.0 || (t.r_abort_Nm > 0.0 && !(t.r_abort_Nm > floor)))
    throw std::invalid_argument("monitor.r_abort: " + std::to_string(t.r_abort_Nm) +
                                " N*m; allowed: 0 (none) or > monitor.r_relax (or max monitor.r_low) = " +
                                std::to_string(floor) + " N*m");
  if (!(t.relax_hysteresis_Nm >= 0.0)) throw std::invalid_argument("monitor.relax_hysteresis: must be >= 0 N*m");
}

Mode CollisionMonitor::update(double t_s, const Vec7& r) {
  int j_cd = 0, j_rcd = 0;
  CD_ = (r.cwiseAbs().cwiseQuotient(th_.r_low_Nm)).maxCoeff(&j_cd);  // eq. (23)
  r_CD_ = r.cwiseAbs().maxCoeff(&j_rcd);                              // eq. (25)
  if (CD_ > 1.0) detected_ = true;
  Mode next;
  int joint = j_cd;
  double value = std::abs(r[j_cd]);
  if (mode_ == Mode::Aborted) {
    next = Mode::Aborted;
  } else if (th_.r_abort_Nm > 0.0 && r_CD_ > th_.r_abort_Nm) {
    next = Mode::Aborted;
    joint = j_rcd;
    value = r_CD_;
  } else if (th_.r_relax_Nm > 0.0 &&
             (r_CD_ > th_.r_relax_Nm || (mode_ == Mode::Relaxed && r_CD_ > th_.r_relax_Nm - th_.relax_hysteresis_Nm))) {
    next = Mode::Relaxed;
    joint = j_rcd;
    value = r_CD_;
  } else if (CD_ > 1.0) {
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
