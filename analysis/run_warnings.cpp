#include "analysis/run_warnings.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

namespace lwr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

// The largest ratio(k, j) over ticks and joints; NaN as soon as one is NaN
// (a diverged state must not hide behind its finite part).
template <class Ratio>
JointExtreme extreme(const RunResult& run, const std::vector<Vec7>& series, Ratio ratio) {
  JointExtreme e;
  if (series.empty() || series.size() != run.numTicks()) return e;
  e.per_joint.setConstant(-std::numeric_limits<double>::infinity());
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < series.size(); ++k) {
    for (int j = 0; j < kNumJoints; ++j) {
      const double r = ratio(series[k][j], j);
      if (std::isnan(r)) return JointExtreme{};
      e.per_joint[j] = std::max(e.per_joint[j], r);
      if (r > best) {
        best = r;
        e.joint = j + 1;
        e.t_s = run.t[k];
        e.value = series[k][j];
      }
    }
  }
  e.ratio = best;
  return e;
}

// "joints 5 (2.10), 7 (1.30)" for the joints other than `worst` with a ratio above 1.
std::string othersAbove(const JointExtreme& e) {
  std::string s;
  for (int j = 0; j < kNumJoints; ++j) {
    if (j + 1 == e.joint || !(e.per_joint[j] > 1.0)) continue;
    s += format("%s%d (%.2f)", s.empty() ? "" : ", ", j + 1, e.per_joint[j]);
  }
  return s;
}

// Stop contacts (events stop_onset) of one joint 1..7: how many, the first time.
struct StopContacts {
  int count = 0;
  double first_s = kNaN;
};
StopContacts stopContacts(const RunResult& run, int joint) {
  StopContacts s;
  for (const RunEvent& ev : run.events) {
    if (ev.kind != "stop_onset" || ev.index != joint) continue;
    if (s.count++ == 0) s.first_s = ev.t_s;
  }
  return s;
}

std::string stopText(const StopContacts& s) {
  if (s.count == 0) return "";
  return format("; at its end stop %d time%s, first at t = %.4f s", s.count, s.count == 1 ? "" : "s", s.first_s);
}

void positionWarning(const RunResult& run, const WarningContext& ctx, std::vector<std::string>& out) {
  const JointExtreme e = jointPositionExtreme(run, ctx.q_min_rad, ctx.q_max_rad);
  if (e.joint != 0 && e.ratio > 1.0) {
    const int j = e.joint - 1;
    std::string w = format("joint %d beyond its position limit: %.2f times its half-range from the middle at "
                           "t = %.4f s (q = %.3f rad, limits [%.3f, %.3f] rad)",
                           e.joint, e.ratio, e.t_s, e.value, ctx.q_min_rad[j], ctx.q_max_rad[j]);
    w += stopText(stopContacts(run, e.joint));
    const std::string others = othersAbove(e);
    if (!others.empty()) w += "; also beyond: joints " + others;
    out.push_back(w);
    return;
  }
  // No tick beyond a limit, but a stop reached between two ticks.
  for (int joint = 1; joint <= kNumJoints; ++joint) {
    const StopContacts s = stopContacts(run, joint);
    if (s.count == 0) continue;
    out.push_back(format("joint %d at its end stop between controller ticks: %d stop contact%s, first at t = %.4f s",
                         joint, s.count, s.count == 1 ? "" : "s", s.first_s));
    return;
  }
}

void speedWarning(const RunResult& run, const WarningContext& ctx, std::vector<std::string>& out) {
  const JointExtreme e = jointSpeedExtreme(run, ctx.qd_max_rad_per_s);
  if (e.joint == 0 || !(e.ratio > 1.0)) return;
  std::string w = format("joint %d above its speed limit: %.2f times it at t = %.4f s (|qd| = %.3f rad/s, "
                         "limit %.3f rad/s)",
                         e.joint, e.ratio, e.t_s, std::abs(e.value), ctx.qd_max_rad_per_s[e.joint - 1]);
  const std::string others = othersAbove(e);
  if (!others.empty()) w += "; also above: joints " + others;
  out.push_back(w);
}

void saturationWarning(const RunResult& run, const WarningContext& ctx, std::vector<std::string>& out) {
  if (run.tau_cmd.size() != run.numTicks() || !ctx.tau_max_Nm.allFinite()) return;
  std::array<long, kNumJoints> per_joint{};
  long ticks = 0;
  double first_s = kNaN;
  for (std::size_t k = 0; k < run.tau_cmd.size(); ++k) {
    bool any = false;
    for (int j = 0; j < kNumJoints; ++j) {
      if (!(std::abs(run.tau_cmd[k][j]) > ctx.tau_max_Nm[j])) continue;
      ++per_joint[static_cast<std::size_t>(j)];
      any = true;
    }
    if (!any) continue;
    if (ticks++ == 0) first_s = run.t[k];
  }
  if (ticks <= ctx.checks.saturation_ticks) return;
  std::string joints;
  for (int j = 0; j < kNumJoints; ++j)
    if (per_joint[static_cast<std::size_t>(j)] > 0)
      joints += format("%s%d (%ld)", joints.empty() ? "" : ", ", j + 1, per_joint[static_cast<std::size_t>(j)]);
  out.push_back(format("torque %s on %ld ticks (more than checks.saturation_ticks = %d), first at t = %.4f s; "
                       "joints (ticks): %s",
                       ctx.saturation_clips ? "saturated" : "above its limit, not clipped (control.saturation off),",
                       ticks, ctx.checks.saturation_ticks, first_s, joints.c_str()));
}

void taskWarning(const RunResult& run, const MetricList& metrics, const WarningContext& ctx,
                 std::vector<std::string>& out) {
  if (ctx.abort_requested || !run.status.ok() || metricValue(metrics, "task_completed") != 0.0) return;
  out.push_back(format("task not completed although no abort was asked for: final position error %.1f mm, "
                       "final orientation error %.2f deg (tolerances 1 mm, 1 deg)",
                       1e3 * metricValue(metrics, "final_position_error_m"),
                       kDeg * metricValue(metrics, "final_orientation_error_rad")));
}

// A tick t_k in [t0, t1]?
bool tickWithin(const RunResult& run, double t0, double t1) {
  const auto it = std::lower_bound(run.t.begin(), run.t.end(), t0);
  return it != run.t.end() && *it <= t1;
}

void shortContactWarning(const RunResult& run, std::vector<std::string>& out) {
  int count = 0, link = 0;
  double onset_s = kNaN, length_s = kNaN;
  unsigned links = 0;
  const std::size_t n = run.events.size();
  for (std::size_t i = 0; i < n; ++i) {
    const RunEvent& on = run.events[i];
    if (on.kind != "contact_onset") continue;
    std::size_t k = i + 1;  // the matching loss: the next one of the same link
    while (k < n && !(run.events[k].kind == "contact_loss" && run.events[k].index == on.index)) ++k;
    if (k == n || tickWithin(run, on.t_s, run.events[k].t_s)) continue;
    if (count++ == 0) {
      link = on.index;
      onset_s = on.t_s;
      length_s = run.events[k].t_s - on.t_s;
    }
    if (on.index >= 1 && on.index <= kNumJoints) links |= 1u << (on.index - 1);
  }
  if (count == 0) return;
  std::string w = format("contact too short for the controller to see: link %d touched the obstacle for %.3g us at "
                         "t = %.6f s, between two controller ticks (no row records it)",
                         link, 1e6 * length_s, onset_s);
  if (count > 1) {
    std::string list;
    int n_links = 0;
    for (int j = 0; j < kNumJoints; ++j)
      if (links & (1u << j)) list += format("%s%d", n_links++ ? ", " : "", j + 1);
    w += format("; %d such contacts in all (link%s %s)", count, n_links > 1 ? "s" : "", list.c_str());
  }
  out.push_back(w);
}

}  // namespace

double jointPositionRatio(double q, double q_min, double q_max) {
  if (!(q_min < q_max) || !std::isfinite(q_min) || !std::isfinite(q_max)) return kNaN;
  return std::abs(q - 0.5 * (q_min + q_max)) / (0.5 * (q_max - q_min));
}

JointExtreme jointPositionExtreme(const RunResult& run, const Vec7& q_min, const Vec7& q_max) {
  return extreme(run, run.q, [&](double q, int j) { return jointPositionRatio(q, q_min[j], q_max[j]); });
}

JointExtreme jointSpeedExtreme(const RunResult& run, const Vec7& qd_max) {
  return extreme(run, run.qd, [&](double qd, int j) {
    return qd_max[j] > 0.0 && std::isfinite(qd_max[j]) ? std::abs(qd) / qd_max[j] : kNaN;
  });
}

std::vector<std::string> runWarnings(const RunResult& run, const MetricList& metrics, const WarningContext& ctx) {
  std::vector<std::string> out;
  positionWarning(run, ctx, out);
  speedWarning(run, ctx, out);
  saturationWarning(run, ctx, out);
  taskWarning(run, metrics, ctx, out);
  shortContactWarning(run, out);
  return out;
}

MetricList jointLimitMetrics(const RunResult& run, const WarningContext& ctx) {
  auto joint = [](const JointExtreme& e) { return e.joint ? static_cast<double>(e.joint) : kNaN; };
  return {{"max_joint_position_ratio_joint", joint(jointPositionExtreme(run, ctx.q_min_rad, ctx.q_max_rad))},
          {"max_joint_speed_ratio_joint", joint(jointSpeedExtreme(run, ctx.qd_max_rad_per_s))}};
}

std::string joinWarnings(const std::vector<std::string>& warnings) {
  std::string s;
  for (const std::string& w : warnings) s += (s.empty() ? "" : "\n") + w;
  return s;
}

}  // namespace lwr
