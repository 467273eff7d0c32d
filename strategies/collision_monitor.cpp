#include "strategies/collision_monitor.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lwr {
namespace {

bool anyPositive(const Vec7& v) { return (v.array() > 0.0).any(); }

void requireNonNegative(const Vec7& v, const char* option, const char* unit) {
  if (!(v.minCoeff() >= 0.0))
    throw std::invalid_argument(std::string(option) + ": every joint's must be >= 0 " + unit);
}

}  // namespace

Vec7 dynamicThresholds(const MonitorConfig& m, const ThresholdInputs& in) {
  return detectionThresholds(m) + m.r_low_qd.cwiseProduct(in.qd.cwiseAbs()) +
         m.r_low_qdd.cwiseProduct(in.qdd_ref.cwiseAbs()) + m.r_low_tau.cwiseProduct(in.tau_model.cwiseAbs());
}

CollisionMonitor::CollisionMonitor(const MonitorConfig& c)
    : config_(c),
      r_low_(detectionThresholds(c)),
      r_low_t_(r_low_),
      dynamic_(anyPositive(c.r_low_qd) || anyPositive(c.r_low_qdd) || anyPositive(c.r_low_tau)),
      spikes_(spikeFilterKind(c.spike_filter), c.spike_ticks) {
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
  requireNonNegative(c.r_low_qd, "monitor.r_low_qd", "N*m*s/rad");
  requireNonNegative(c.r_low_qdd, "monitor.r_low_qdd", "N*m*s^2/rad");
  requireNonNegative(c.r_low_tau, "monitor.r_low_tau", "");
}

Mode CollisionMonitor::update(double t_s, const Vec7& r, const ThresholdInputs& in) {
  // Static thresholds stay r0 itself, not r0 + 0·|x|: bit-identical to the
  // constant monitor, and immune to a non-finite input.
  if (dynamic_) r_low_t_ = dynamicThresholds(config_, in);
  int j_cd = 0, j_rcd = 0;
  CD_ = (r.cwiseAbs().cwiseQuotient(r_low_t_)).maxCoeff(&j_cd);  // eq. (23)
  r_CD_ = r.cwiseAbs().maxCoeff(&j_rcd);                         // eq. (25)
  detecting_ = spikes_.update(r, r_low_t_);
  if (detecting_) detected_ = true;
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
