// Reference trajectory of De Luca & Ferrajoli 2008, sec. VI (see
// trajectory.h for the profile and the closed-form v_max, a_max).
#include "experiments/sim/trajectory.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lwr {
namespace {

[[noreturn]] void invalid(const char* where, const char* parameter, const char* range, double value) {
  std::ostringstream msg;
  msg.precision(10);  // enough to recognise the value typed, without binary noise
  msg << where << ": " << parameter << " must be " << range << ", got " << value;
  throw std::invalid_argument(msg.str());
}

// Written as !(x > 0) etc. so that NaN, which fails every comparison, is
// rejected by the same test as an out-of-range value.
void requireFinitePositive(const char* parameter, double v) {
  if (!(v > 0.0) || !std::isfinite(v))
    invalid("TrapezoidalAccelerationProfile", parameter, "finite and > 0", v);
}

}  // namespace

TrapezoidalAccelerationProfile::TrapezoidalAccelerationProfile(double line_length_m, double motion_time_s,
                                                               double ramp_fraction, double cruise_fraction)
    : length_m_(line_length_m),
      motion_time_s_(motion_time_s),
      ramp_fraction_(ramp_fraction),
      cruise_fraction_(cruise_fraction) {
  requireFinitePositive("line_length_m", line_length_m);
  requireFinitePositive("motion_time_s", motion_time_s);
  // r > 0.5 would make the up and down ramps of one phase overlap; r = 0 is a
  // jump in s̈ (infinite jerk), exactly what the profile exists to avoid.
  if (!(ramp_fraction > 0.0 && ramp_fraction <= 0.5))
    invalid("TrapezoidalAccelerationProfile", "ramp_fraction", "in (0, 0.5]", ramp_fraction);
  // c = 1 would leave no time to accelerate.
  if (!(cruise_fraction >= 0.0 && cruise_fraction < 1.0))
    invalid("TrapezoidalAccelerationProfile", "cruise_fraction", "in [0, 1)", cruise_fraction);

  const double L = line_length_m, T = motion_time_s;
  const double Ta = 0.5 * (1.0 - cruise_fraction) * T;  // each of the two phases
  const double Tc = cruise_fraction * T;                // cruise
  const double tau = ramp_fraction * Ta;                // each jerk segment
  const double d = Ta - 2.0 * tau;                      // constant-s̈ segment; 0 when r = 0.5

  // By the symmetry of each phase about its midpoint (v(t) + v(T_a - t) =
  // v_max), the acceleration phase covers v_max T_a / 2, hence
  // L = v_max (T_a + T_c); the area under s̈ over the phase is v_max.
  v_max_m_per_s_ = L / (Ta + Tc);
  a_max_m_per_s2_ = v_max_m_per_s_ / (Ta * (1.0 - ramp_fraction));
  j_max_m_per_s3_ = a_max_m_per_s2_ / tau;

  const double v = v_max_m_per_s_, a = a_max_m_per_s2_, j = j_max_m_per_s3_;
  // States at the phase-internal boundaries, in closed form.
  const double s_tau = a * tau * tau / 6.0;                     // end of the ramp up
  const double v_tau = 0.5 * a * tau;
  const double s_Ta_tau = s_tau + v_tau * d + 0.5 * a * d * d;  // start of the ramp down
  const double v_Ta_tau = v - v_tau;
  const double s_Ta = 0.5 * v * Ta;                             // end of the phase

  // The deceleration phase is the point mirror of the acceleration phase:
  // s(T - t) = L - s(t), ṡ(T - t) = ṡ(t), s̈(T - t) = -s̈(t), so its start
  // states are the mirrored end states of the acceleration segments.
  const Segment all[] = {
      {0.0, 0.0, 0.0, 0.0, j},                            // s̈: 0 → a_max
      {tau, s_tau, v_tau, a, 0.0},                        // s̈ = a_max
      {Ta - tau, s_Ta_tau, v_Ta_tau, a, -j},              // s̈: a_max → 0
      {Ta, s_Ta, v, 0.0, 0.0},                            // cruise at v_max
      {Ta + Tc, L - s_Ta, v, 0.0, -j},                    // s̈: 0 → -a_max
      {Ta + Tc + tau, L - s_Ta_tau, v_Ta_tau, -a, 0.0},   // s̈ = -a_max
      {T - tau, L - s_tau, v_tau, -a, j},                 // s̈: -a_max → 0
  };
  const double durations[] = {tau, d, tau, Tc, tau, d, tau};
  // Empty pieces (no cruise; r = 0.5) are dropped, so that at() never
  // selects a zero-length segment whose start state is only a limit.
  for (int k = 0; k < 7; ++k)
    if (durations[k] > 0.0) segments_.push_back(all[k]);
}

ProfileSample TrapezoidalAccelerationProfile::at(double t) const {
  if (std::isnan(t)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan};
  }
  if (t <= 0.0) return {0.0, 0.0, 0.0};
  // At T itself the last cubic gives L to rounding; the exact rest state is
  // returned instead so that s(T) = L holds bit for bit.
  if (t >= motion_time_s_) return {length_m_, 0.0, 0.0};
  std::size_t k = segments_.size() - 1;
  while (k > 0 && segments_[k].t0_s > t) --k;
  const Segment& g = segments_[k];
  const double u = t - g.t0_s;
  // Exact integration of constant jerk from the segment's start state.
  return {g.s0_m + u * (g.v0_m_per_s + u * (0.5 * g.a0_m_per_s2 + u * g.jerk_m_per_s3 / 6.0)),
          g.v0_m_per_s + u * (g.a0_m_per_s2 + 0.5 * u * g.jerk_m_per_s3), g.a0_m_per_s2 + u * g.jerk_m_per_s3};
}

std::vector<double> TrapezoidalAccelerationProfile::segmentBoundaries() const {
  std::vector<double> times;
  double jerk = 0.0;  // at rest before the motion
  for (const Segment& g : segments_) {
    if (g.jerk_m_per_s3 != jerk) times.push_back(g.t0_s);
    jerk = g.jerk_m_per_s3;
  }
  times.push_back(motion_time_s_);  // the last piece (s̈: -a_max → 0) has jerk ≠ 0
  return times;
}

LineTrajectory::LineTrajectory(const Vec3& start_m, const Vec3& direction,
                               const TrapezoidalAccelerationProfile& profile, double rest_before_s)
    : start_m_(start_m), profile_(profile), rest_before_s_(rest_before_s) {
  if (!start_m.allFinite()) throw std::invalid_argument("LineTrajectory: start_m must be finite");
  const double n = direction.norm();
  if (!(n > 0.0) || !std::isfinite(n)) {
    std::ostringstream msg;
    msg << "LineTrajectory: line_direction must be a finite non-zero vector, got (" << direction.x() << ", "
        << direction.y() << ", " << direction.z() << ")";
    throw std::invalid_argument(msg.str());
  }
  direction_ = direction / n;
  if (!(rest_before_s >= 0.0) || !std::isfinite(rest_before_s))
    invalid("LineTrajectory", "rest_before_s", "finite and >= 0", rest_before_s);
}

CartesianReference LineTrajectory::at(double t_run_s) const {
  const ProfileSample s = profile_.at(t_run_s - rest_before_s_);
  CartesianReference r;
  r.p_m = start_m_ + s.s_m * direction_;
  r.pd_m_per_s = s.sd_m_per_s * direction_;
  r.pdd_m_per_s2 = s.sdd_m_per_s2 * direction_;
  return r;
}

TrapezoidalAccelerationProfile makeProfile(const TrajectoryConfig& t) {
  return TrapezoidalAccelerationProfile(t.length, t.duration, t.ramp_fraction, t.cruise_fraction);
}

LineTrajectory makeLineTrajectory(const TrajectoryConfig& t, const Vec3& start_m) {
  return LineTrajectory(start_m, t.direction, makeProfile(t), t.rest_before);
}

}  // namespace lwr
