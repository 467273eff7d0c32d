#include "analysis/pipeline_study.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/pipeline_metrics.h"

namespace lwr {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct CaseRow {
  int level = 0, row = 0, column = 0;  // confusion indices (row 0-based link)
  bool scored = false;
  double isolation = kNaN, force = kNaN, force_filtered = kNaN, point = kNaN, classification = kNaN, delay = kNaN;
};

double medianOf(const std::vector<CaseRow>& rows, int level, int link, double CaseRow::*member) {
  std::vector<double> v;
  for (const CaseRow& c : rows)
    if (c.level == level && c.scored && (link == 0 || c.row + 1 == link) && std::isfinite(c.*member))
      v.push_back(c.*member);
  return linearQuantile(v, 0.5);
}

PipelineStudyGroup groupOf(const std::vector<CaseRow>& rows, const PipelineStudyAnalysis& a, int level, int link) {
  PipelineStudyGroup g;
  g.level = level;
  g.tau_noise_Nm = a.tau_noise_Nm[static_cast<std::size_t>(level)];
  g.q_noise_rad = a.q_noise_rad[static_cast<std::size_t>(level)];
  g.link = link;
  for (const CaseRow& c : rows) {
    if (c.level != level || (link != 0 && c.row + 1 != link)) continue;
    g.cases += 1.0;
    g.scored_cases += c.scored ? 1.0 : 0.0;
  }
  g.isolation_accuracy = medianOf(rows, level, link, &CaseRow::isolation);
  g.identification_error = medianOf(rows, level, link, &CaseRow::force);
  g.identification_error_filtered = medianOf(rows, level, link, &CaseRow::force_filtered);
  g.contact_point_error_m = medianOf(rows, level, link, &CaseRow::point);
  g.classification_accuracy = medianOf(rows, level, link, &CaseRow::classification);
  g.detection_delay_s = medianOf(rows, level, link, &CaseRow::delay);
  return g;
}

}  // namespace

PipelineStudyAnalysis analyzePipelineStudy(const H5Summary& summary) {
  const std::vector<double> level = summary.column("noise_level"), target = summary.column("target_link"),
                            tau_noise = summary.column("sensors.tau_noise"), q_noise = summary.column("sensors.q_noise"),
                            true_link = summary.column("true_link_mode"),
                            isolated = summary.column("isolated_link_mode"),
                            isolation = summary.column("isolation_accuracy"),
                            force = summary.column("identification_error_median"),
                            force_f = summary.column("identification_error_filtered_median"),
                            point = summary.column("contact_point_error_m"),
                            cls = summary.column("classification_accuracy"),
                            delay = summary.column("detection_delay_s");
  PipelineStudyAnalysis a;
  std::vector<CaseRow> rows;
  for (std::size_t i = 0; i < level.size(); ++i) {
    CaseRow c;
    c.level = static_cast<int>(level[i]);
    if (static_cast<std::size_t>(c.level) >= a.tau_noise_Nm.size()) {
      a.tau_noise_Nm.resize(static_cast<std::size_t>(c.level) + 1, kNaN);
      a.q_noise_rad.resize(static_cast<std::size_t>(c.level) + 1, kNaN);
    }
    a.tau_noise_Nm[static_cast<std::size_t>(c.level)] = tau_noise[i];
    a.q_noise_rad[static_cast<std::size_t>(c.level)] = q_noise[i];
    c.scored = std::isfinite(true_link[i]) && true_link[i] >= 1.0;
    c.row = static_cast<int>(c.scored ? true_link[i] : target[i]) - 1;
    c.column = c.scored ? static_cast<int>(isolated[i]) : static_cast<int>(kConfusionColumns) - 1;
    c.isolation = isolation[i];
    c.force = force[i];
    c.force_filtered = force_f[i];
    c.point = point[i];
    c.classification = cls[i];
    c.delay = delay[i];
    rows.push_back(c);
  }
  ConfusionMatrix zero{};
  a.confusion.assign(a.tau_noise_Nm.size(), zero);
  for (const CaseRow& c : rows)
    if (c.row >= 0 && c.row < 7 && c.column >= 0 && c.column < static_cast<int>(kConfusionColumns))
      a.confusion[static_cast<std::size_t>(c.level)][static_cast<std::size_t>(c.row)][static_cast<std::size_t>(c.column)] += 1.0;
  for (int l = 0; l < static_cast<int>(a.tau_noise_Nm.size()); ++l)
    for (int link = 0; link <= 7; ++link) a.groups.push_back(groupOf(rows, a, l, link));
  return a;
}

}  // namespace lwr
