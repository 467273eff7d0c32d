#include "analysis/pipeline_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace lwr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kUnobservableLever_m = 1e-6;  // joint torque per newton below this: unseen

// The per-link force through the observer's filter at every row (see the header).
std::vector<LinkVec3> filteredForces(const RunResult& run, double K_I) {
  const std::size_t n = run.numTicks();
  std::vector<LinkVec3> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = 0; j < static_cast<std::size_t>(kNumJoints); ++j) {
      if (k == 0) {
        out[k][j] = Vec3::Zero();  // r_0 = 0: the observer's start
        continue;
      }
      const double d = std::exp(-K_I * (run.t[k] - run.t[k - 1]));
      out[k][j] = d * out[k - 1][j] + (1.0 - d) * 0.5 * (run.contact_force[k - 1][j] + run.contact_force[k][j]);
    }
  }
  return out;
}

struct TickTruth {
  int link = 0;  // most distal link in contact, 1..7; 0 none
  bool observable = false;
};

// The class of the obstacles in contact at row k by the scenario's labels (0: none touches).
int trueClassAt(const RunResult& run, const MetricsContext& ctx, std::size_t k) {
  int cls = 0;
  for (std::size_t i = 0; i < kMaxObstacles; ++i) {
    if (run.obstacle_force[k][i].norm() == 0.0) continue;
    if (!ctx.obstacle_intentional[i]) return 1;
    cls = 2;
  }
  return cls;
}

// The most frequent value of v in 0..7 (the lower on a tie); NaN when v is empty.
double modeOf(const std::vector<int>& v) {
  if (v.empty()) return kNaN;
  std::array<std::size_t, kNumJoints + 1> count{};
  for (int x : v) ++count[static_cast<std::size_t>(std::clamp(x, 0, kNumJoints))];
  return static_cast<double>(std::max_element(count.begin(), count.end()) - count.begin());
}

TickTruth truthAt(const RunResult& run, std::size_t k) {
  TickTruth t;
  double total = 0.0;
  for (int j = 0; j < kNumJoints; ++j) {
    const double f = run.contact_force[k][static_cast<std::size_t>(j)].norm();
    total += f;
    if (f > 0.0) t.link = j + 1;
  }
  t.observable = t.link > 0 && run.tau_ext[k].cwiseAbs().maxCoeff() > kUnobservableLever_m * total;
  return t;
}

template <class T>
bool hasRows(const std::vector<T>& series, std::size_t n) {
  return series.size() == n;
}

}  // namespace

double linearQuantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

MetricList pipelineMetrics(const RunResult& run, const MetricsContext& ctx, const std::vector<bool>& detect) {
  const std::size_t n = run.numTicks();
  MetricList out = {{"isolation_accuracy", kNaN},
                    {"isolation_ticks", kNaN},
                    {"unobservable_contact_ticks", kNaN},
                    {"identification_error_median", kNaN},
                    {"identification_error_p90", kNaN},
                    {"identification_error_filtered_median", kNaN},
                    {"identification_error_filtered_p90", kNaN},
                    {"contact_point_error_m", kNaN},
                    {"classification_accuracy", kNaN},
                    {"true_link_mode", kNaN},
                    {"isolated_link_mode", kNaN}};
  if (n == 0 || !hasRows(detect, n) || !hasRows(run.isolated_link, n) || !hasRows(run.force_estimate, n) ||
      !hasRows(run.contact_point_estimate, n) || !hasRows(run.contact_force, n) || !hasRows(run.contact_point, n) ||
      !hasRows(run.tau_ext, n))
    return out;
  // Files from before the classification have no contact_class: that score alone is NaN.
  const bool classes = hasRows(run.contact_class, n) && hasRows(run.obstacle_force, n);
  const double K_I = ctx.observer_K_I_per_s.mean();
  const std::vector<LinkVec3> filtered = std::isfinite(K_I) ? filteredForces(run, K_I) : std::vector<LinkVec3>();
  std::size_t scored = 0, right = 0, unobservable = 0, classified = 0;
  std::vector<int> true_links, isolated_links;
  std::vector<double> force_err, filtered_err, point_err;
  for (std::size_t k = 0; k < n; ++k) {
    const TickTruth truth = truthAt(run, k);
    if (truth.link == 0) continue;
    if (!truth.observable) {
      ++unobservable;
      continue;
    }
    if (!detect[k]) continue;
    ++scored;
    right += run.isolated_link[k] == truth.link;
    if (classes) classified += run.contact_class[k] == trueClassAt(run, ctx, k);
    true_links.push_back(truth.link);
    isolated_links.push_back(run.isolated_link[k]);
    if (run.isolated_link[k] == 0) continue;
    const auto j = static_cast<std::size_t>(truth.link - 1);
    const Vec3& F = run.contact_force[k][j];
    force_err.push_back((run.force_estimate[k] - F).norm() / F.norm());
    point_err.push_back((run.contact_point_estimate[k] - run.contact_point[k][j]).norm());
    if (!filtered.empty() && filtered[k][j].norm() > 0.0)
      filtered_err.push_back((run.force_estimate[k] - filtered[k][j]).norm() / filtered[k][j].norm());
  }
  out[0].second = scored ? static_cast<double>(right) / static_cast<double>(scored) : kNaN;
  out[1].second = static_cast<double>(scored);
  out[2].second = static_cast<double>(unobservable);
  out[3].second = linearQuantile(force_err, 0.5);
  out[4].second = linearQuantile(force_err, 0.9);
  out[5].second = linearQuantile(filtered_err, 0.5);
  out[6].second = linearQuantile(filtered_err, 0.9);
  out[7].second = linearQuantile(point_err, 0.5);
  out[8].second = scored && classes ? static_cast<double>(classified) / static_cast<double>(scored) : kNaN;
  out[9].second = modeOf(true_links);
  out[10].second = modeOf(isolated_links);
  return out;
}

}  // namespace lwr
