#include "analysis/iso15066_verdict.h"

#include <algorithm>
#include <cmath>

namespace lwr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The largest ratio that can fail (NaN ratios are not judged: no impact speed
// without a contact onset).
double worstRatio(const Iso15066Verdict& v) {
  double w = 0.0;
  for (double r : {v.force_ratio, v.pressure_ratio, v.energy_ratio, v.speed_ratio, v.speed_ratio_effective})
    if (!std::isnan(r)) w = std::max(w, r);
  return w;
}

// Reduced mass of the two-body model, ISO/TS 15066 eq. (A.4).
double reducedMass(double m_robot, double m_human) { return 1.0 / (1.0 / m_robot + 1.0 / m_human); }

}  // namespace

Iso15066Verdict iso15066RegionVerdict(const Iso15066Obstacle& o, double F, double r_link, double v_n, double M,
                                      double m_u) {
  const BodyRegion& reg = *o.region;
  Iso15066Verdict v;
  v.region = reg.name;
  v.peak_force_N = F;
  const double F_T = reg.forceTransientN(), k_H = reg.stiffness_N_per_m;
  v.force_ratio = F / F_T;
  const double delta = F > 0.0 ? std::pow(F / o.stiffness, 1.0 / o.exponent) : 0.0;
  const double R = o.radius_m > 0.0 ? 1.0 / (1.0 / r_link + 1.0 / o.radius_m) : r_link;
  const double area = delta < R ? M_PI * (2.0 * R * delta - delta * delta) : M_PI * R * R;
  v.pressure_Pa = F > 0.0 ? F / area : 0.0;
  v.pressure_ratio = v.pressure_Pa / reg.pressureTransientPa();
  v.energy_J = o.stiffness * std::pow(delta, o.exponent + 1.0) / (o.exponent + 1.0);
  v.energy_ratio = v.energy_J / (F_T * F_T / (2.0 * k_H));
  // ISO/TS 15066 eq. (A.6): v_max = F_T / sqrt(μ k), m_R = M/2 + m_L (A.5).
  v.speed_limit_m_per_s = F_T / std::sqrt(reducedMass(M, reg.mass_kg) * k_H);
  v.speed_ratio = F > 0.0 ? v_n / v.speed_limit_m_per_s : kNaN;
  v.speed_ratio_effective = F > 0.0 ? v_n / (F_T / std::sqrt(reducedMass(m_u, reg.mass_kg) * k_H)) : kNaN;
  const bool forbidden = !reg.transient_permitted && F > 0.0;
  v.verdict = forbidden || worstRatio(v) > 1.0 ? "fail" : "pass";
  return v;
}

Iso15066Verdict iso15066Verdict(const RunResult& run, const MetricList& metrics, const Iso15066Context& ctx) {
  Iso15066Verdict worst;
  const double v_n = metricValue(metrics, "impact_speed_normal_m_per_s");
  for (int i = 0; i < kMaxObstacles; ++i) {
    const Iso15066Obstacle& o = ctx.obstacles[static_cast<std::size_t>(i)];
    if (!o.region) continue;
    double F = 0.0;
    int link = 0;
    for (std::size_t k = 0; k < run.obstacle_force.size(); ++k) {
      const double f = run.obstacle_force[k][static_cast<std::size_t>(i)].norm();
      if (f > F) F = f, link = run.obstacle_link[k][static_cast<std::size_t>(i)];
    }
    if (ctx.num_obstacles == 1) {
      const double events = metricValue(metrics, "peak_contact_force_N");
      const double peak_link = metricValue(metrics, "peak_contact_link");
      if (events > F) F = events, link = std::isnan(peak_link) ? link : static_cast<int>(peak_link);
    }
    const double r_link = link >= 1 ? ctx.link_radius_m[static_cast<std::size_t>(link - 1)] : ctx.link_radius_m[0];
    const Iso15066Verdict v =
        iso15066RegionVerdict(o, F, r_link, v_n, 0.5 * ctx.robot_mass_kg + ctx.payload_kg, ctx.effective_mass_kg);
    const bool first = worst.verdict == "n/a";
    const bool worse = (v.verdict == "fail" && worst.verdict != "fail") ||
                       (v.verdict == worst.verdict && worstRatio(v) > worstRatio(worst));
    if (first || worse) worst = v;
  }
  return worst;
}

void appendIso15066(const Iso15066Verdict& v, RunResult& run) {
  run.metrics.emplace_back("iso15066_force_ratio", v.force_ratio);
  run.metrics.emplace_back("iso15066_pressure_ratio", v.pressure_ratio);
  run.metrics.emplace_back("iso15066_energy_ratio", v.energy_ratio);
  run.metrics.emplace_back("iso15066_speed_ratio", v.speed_ratio);
  run.metrics.emplace_back("iso15066_speed_ratio_effective_mass", v.speed_ratio_effective);
  run.metrics.emplace_back("iso15066_peak_force_N", v.peak_force_N);
  run.metrics.emplace_back("iso15066_pressure_Pa", v.pressure_Pa);
  run.metrics.emplace_back("iso15066_speed_limit_m_per_s", v.speed_limit_m_per_s);
  run.text_metrics.emplace_back("iso15066_region", v.region);
  run.text_metrics.emplace_back("iso15066_verdict", v.verdict);
}

}  // namespace lwr
