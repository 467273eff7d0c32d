#pragma once
// The analysis of lwr-batch --study pipeline (experiments/batch/pipeline_study.h,
// docs/pipeline.md "The pipeline study"), from the finished file's /summary:
// per case the placed link (`target_link`), the noise level (`noise_level`,
// `sensors.tau_noise`, `sensors.q_noise`) and the pipeline's metrics
// (analysis/pipeline_metrics.h).
//  - confusion[level][true][isolated]: cases whose most frequent true link
//    over the scored ticks (true_link_mode, 1..7, row true − 1) had the most
//    frequent isolated_link (isolated_link_mode, column 0..7); a case with no
//    scored tick counts in column 8 of its placed link's row;
//  - groups: per noise level and link (0: every link) the case counts and the
//    median over the scored cases of each score.
#include <array>
#include <string>
#include <vector>

#include "analysis/hdf5_reader.h"

namespace lwr {

inline constexpr std::size_t kConfusionColumns = 9;  // isolated 0..7, then "not scored"
using ConfusionMatrix = std::array<std::array<double, kConfusionColumns>, 7>;

struct PipelineStudyGroup {
  int level = 0;            // 0-based noise level
  double tau_noise_Nm = 0.0, q_noise_rad = 0.0;
  int link = 0;             // 1..7 by true (or placed) link; 0 every case of the level
  double cases = 0.0, scored_cases = 0.0;
  // Medians over the scored cases of each case's score (NaN without one).
  double isolation_accuracy = 0.0, identification_error = 0.0, identification_error_filtered = 0.0,
         contact_point_error_m = 0.0, classification_accuracy = 0.0, detection_delay_s = 0.0;
};

struct PipelineStudyAnalysis {
  std::vector<double> tau_noise_Nm, q_noise_rad;  // per level
  std::vector<ConfusionMatrix> confusion;         // per level
  std::vector<PipelineStudyGroup> groups;         // level-major: all links, then links 1..7
};

// Throws std::out_of_range when a needed /summary column is missing.
PipelineStudyAnalysis analyzePipelineStudy(const H5Summary& summary);

}  // namespace lwr
