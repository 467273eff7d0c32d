// The claims study's analysis (analysis/claims_analysis.h).
#include "analysis/claims_analysis.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <map>
#include <stdexcept>

namespace lwr {
namespace {

// The /summary columns the analysis reads, per case.
struct Columns {
  std::vector<double> scene, test, stiffness, force, pos, ori, final_ori, relax, abort, impacts, rest, warnings,
      peak_link;
};

std::vector<double> column(const H5Summary& s, const std::string& name) {
  try {
    return s.column(name);
  } catch (const std::out_of_range&) {
    throw std::runtime_error("claims study: /summary has no column '" + name + "'");
  }
}

Columns readColumns(const H5Summary& s) {
  return Columns{column(s, "scene"),
                 column(s, "paper_test"),
                 column(s, "obstacle.stiffness"),
                 column(s, "peak_contact_force_N"),
                 column(s, "max_position_error_m"),
                 column(s, "max_orientation_error_rad"),
                 column(s, "final_orientation_error_rad"),
                 column(s, "relax_time_s"),
                 column(s, "abort_time_s"),
                 column(s, "num_impacts"),
                 column(s, "rest_time_s"),
                 column(s, "num_warnings"),
                 column(s, "peak_contact_link")};
}

// The scene's values from the rows of its tests (row[k]: test k + 1, or -1).
ClaimsScene sceneValues(const H5Summary& s, const Columns& c, double scene, const int row[3]) {
  ClaimsScene out;
  out.scene = scene;
  const double nan = std::nan("");
  out.ok = true;
  out.stiffness_N_per_m = nan;
  for (int k = 0; k < 3; ++k) {
    const bool present = row[k] >= 0;
    out.ok = out.ok && present && s.rows[static_cast<std::size_t>(row[k])].status.ok();
    const std::size_t r = present ? static_cast<std::size_t>(row[k]) : 0;
    out.peak_force_N[k] = present ? c.force[r] : nan;
    out.max_position_error_m[k] = present ? c.pos[r] : nan;
    out.max_orientation_error_rad[k] = present ? c.ori[r] : nan;
    out.warnings[k] = present ? c.warnings[r] : nan;
    if (present && std::isnan(out.stiffness_N_per_m)) out.stiffness_N_per_m = c.stiffness[r];
  }
  out.link = row[0] >= 0 ? c.peak_link[static_cast<std::size_t>(row[0])] : nan;
  out.force_ratio = out.peak_force_N[1] / out.peak_force_N[0];
  out.position_error_ratio = out.max_position_error_m[1] / out.max_position_error_m[0];
  out.orientation_error_ratio = out.max_orientation_error_rad[1] / out.max_orientation_error_rad[0];
  out.compared = out.ok && std::isfinite(out.force_ratio) && std::isfinite(out.position_error_ratio);
  const std::size_t r2 = row[1] >= 0 ? static_cast<std::size_t>(row[1]) : 0;
  out.final_orientation_error_test2_rad = row[1] >= 0 ? c.final_ori[r2] : nan;
  out.relaxed = row[1] >= 0 && !std::isnan(c.relax[r2]);
  out.orientation_recovered = out.relaxed && out.final_orientation_error_test2_rad < kRecoveredOrientationRad;
  const std::size_t r3 = row[2] >= 0 ? static_cast<std::size_t>(row[2]) : 0;
  out.abort_time_s = row[2] >= 0 ? c.abort[r3] : nan;
  out.impacts_test3 = row[2] >= 0 ? c.impacts[r3] : nan;
  out.rest_after_abort_s = row[2] >= 0 ? c.rest[r3] - c.abort[r3] : nan;
  out.cuts_force = out.force_ratio < 1.0;
  out.cuts_position_error = out.position_error_ratio < 1.0;
  return out;
}

Quartiles quartiles(const std::vector<double>& v) {
  return Quartiles{percentileLinear(v, 0.25), percentileLinear(v, 0.5), percentileLinear(v, 0.75)};
}

double share(std::size_t count, std::size_t n) {
  return n ? static_cast<double>(count) / static_cast<double>(n) : std::nan("");
}

ClaimsGroup named(const std::string& name, const std::string& kind, double lo, double hi) {
  ClaimsGroup g;
  g.name = name;
  g.kind = kind;
  g.lo = lo;
  g.hi = hi;
  return g;
}

// The summary of the compared scenes that `in` selects.
template <class In>
ClaimsGroup group(const std::vector<ClaimsScene>& scenes, ClaimsGroup g, In in) {
  std::vector<double> force, pos, ori, rest;
  std::size_t f = 0, p = 0, both = 0, recovered = 0, aborted = 0, warned = 0;
  for (const ClaimsScene& s : scenes) {
    if (!s.compared || !in(s)) continue;
    ++g.scenes;
    force.push_back(s.force_ratio);
    pos.push_back(s.position_error_ratio);
    ori.push_back(s.orientation_error_ratio);
    rest.push_back(s.rest_after_abort_s);
    f += s.cuts_force;
    p += s.cuts_position_error;
    both += s.cuts_force && s.cuts_position_error;
    recovered += s.orientation_recovered;
    aborted += !std::isnan(s.abort_time_s);
    warned += s.warnings[0] > 0 || s.warnings[1] > 0 || s.warnings[2] > 0;
  }
  g.share_cuts_force = share(f, g.scenes);
  g.share_cuts_position_error = share(p, g.scenes);
  g.share_cuts_both = share(both, g.scenes);
  g.share_orientation_recovered = share(recovered, g.scenes);
  g.share_aborted = share(aborted, g.scenes);
  g.share_warned = share(warned, g.scenes);
  g.force_ratio = quartiles(force);
  g.position_error_ratio = quartiles(pos);
  g.orientation_error_ratio = quartiles(ori);
  g.rest_after_abort_s = quartiles(rest);
  return g;
}

std::string edgeText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  std::string s = buf;  // "1e+03" -> "1e3", "3.16e+03" -> "3.16e3"
  const std::size_t e = s.find("e+0");
  if (e != std::string::npos) s.replace(e, 3, "e");
  return s;
}

}  // namespace

std::vector<double> claimsStiffnessEdges() { return {1e3, std::pow(10.0, 3.5), 1e4, std::pow(10.0, 4.5), 1e5}; }

double percentileLinear(std::vector<double> values, double p) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
               values.end());
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  const double h = static_cast<double>(n - 1) * p;
  if (h >= static_cast<double>(n - 1)) return values[n - 1];
  const double lo = std::floor(h);
  const double t = h - lo;
  const double a = values[static_cast<std::size_t>(lo)], b = values[static_cast<std::size_t>(lo) + 1];
  const double d = b - a;
  // numpy's _lerp: from the lower value below t = 0.5, from the upper one above.
  return t >= 0.5 ? b - d * (1.0 - t) : a + d * t;
}

ClaimsAnalysis analyzeClaims(const H5Summary& summary) {
  const Columns c = readColumns(summary);
  std::map<double, std::array<int, 3>> rows;  // scene -> the rows of its tests
  for (std::size_t i = 0; i < summary.rows.size(); ++i) {
    const double t = c.test[i];
    if (!(t == 1.0 || t == 2.0 || t == 3.0) || std::isnan(c.scene[i]))
      throw std::runtime_error("claims study: /summary row " + summary.rows[i].name +
                               " has no scene and paper_test 1..3");
    auto it = rows.try_emplace(c.scene[i], std::array<int, 3>{-1, -1, -1}).first;
    it->second[static_cast<std::size_t>(t) - 1] = static_cast<int>(i);
  }
  ClaimsAnalysis out;
  for (const auto& [scene, r] : rows) out.scenes.push_back(sceneValues(summary, c, scene, r.data()));
  out.groups.push_back(group(out.scenes, named("all", "all", std::nan(""), std::nan("")), [](const ClaimsScene&) { return true; }));
  const std::vector<double> edges = claimsStiffnessEdges();
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    const double lo = edges[b], hi = edges[b + 1];
    const bool last = b + 2 == edges.size();
    const ClaimsGroup g = named("stiffness " + edgeText(lo) + "-" + edgeText(hi), "stiffness", lo, hi);
    out.groups.push_back(group(out.scenes, g, [&](const ClaimsScene& s) {
      return s.stiffness_N_per_m >= lo && (s.stiffness_N_per_m < hi || (last && s.stiffness_N_per_m == hi));
    }));
  }
  std::vector<double> links;
  for (const ClaimsScene& s : out.scenes)
    if (s.compared && !std::isnan(s.link) && std::find(links.begin(), links.end(), s.link) == links.end())
      links.push_back(s.link);
  std::sort(links.begin(), links.end());
  for (const double l : links) {
    const ClaimsGroup g = named("link " + std::to_string(static_cast<int>(l)), "link", l, l);
    out.groups.push_back(group(out.scenes, g, [l](const ClaimsScene& s) { return s.link == l; }));
  }
  return out;
}

}  // namespace lwr
