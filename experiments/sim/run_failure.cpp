#include "experiments/sim/run_failure.h"

#include <cmath>
#include <cstdio>

namespace lwr {
namespace {

std::string number(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// "link 4 (12.0 mm deep), link 5 (0.3 mm deep)" or "no link".
std::string contactList(const Vec7& penetration) {
  std::string s;
  for (int j = 0; j < kNumJoints; ++j)
    if (penetration[j] > 0.0)
      s += (s.empty() ? "link " : ", link ") + std::to_string(j + 1) + " (" + number("%.1f", 1e3 * penetration[j]) +
           " mm deep)";
  return s.empty() ? "no link" : s;
}

}  // namespace

std::string runawayReason(double t_s, const Vec7& qd, double limit_rad_per_s, const ContactSnapshot* contact) {
  int j = 0;
  qd.cwiseAbs().maxCoeff(&j);
  Vec7 penetration = Vec7::Zero();
  if (contact)
    for (int k = 0; k < kNumJoints; ++k) penetration[k] = contact->links[static_cast<std::size_t>(k)].penetration_m;
  return "runaway joint speed: joint " + std::to_string(j + 1) + " at " + number("%.4g", std::abs(qd[j])) +
         " rad/s at t = " + number("%.4f", t_s) + " s (the simulation stops above " +
         number("%.4g", limit_rad_per_s) + " rad/s); in contact then: " + contactList(penetration);
}

std::string nonFiniteReason(double t_s, const Vec7& q, const Vec7& qd, const RunResult& record) {
  int j = 0;
  while (j < kNumJoints - 1 && std::isfinite(q[j]) && std::isfinite(qd[j])) ++j;
  std::string s = "non-finite joint state: joint " + std::to_string(j + 1) + " (q = " + number("%.4g", q[j]) +
                  " rad, qd = " + number("%.4g", qd[j]) + " rad/s) at t = " + number("%.4f", t_s) + " s";
  if (record.penetration.empty() || record.t.empty()) return s + "; no tick recorded before";
  return s + "; in contact at the last tick (t = " + number("%.4f", record.t.back()) +
         " s): " + contactList(record.penetration.back());
}

std::string stepBudgetReason(long budget, double tick_t_s, double t_s) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "more than %ld integrator steps (integrator.max_steps_per_tick) in the control period from t = %.4f s, "
                "stuck at t = %.10g s: a runaway (a huge force or torque?) or a step size that cannot advance",
                budget, tick_t_s, t_s);
  return buf;
}

}  // namespace lwr
