#pragma once
// lwr-batch --study pipeline (docs/pipeline.md, "The pipeline study";
// docs/batch.md): the collision pipeline (isolation, identification,
// localisation, classification) scored against the truth over random
// contacts on every link at several sensor noise levels. On the base scene
// (the default one: the paper's test 1, strategy nullspace, unless the
// text's other sections change it) the sphere is placed on link L's path
// (experiments/sim/scene_placement.h) at a random time fraction u_t in
// [0.15, 0.85] of the motion and a random distance u_d·length along the
// link's capsule axis (u uniform, std::mt19937_64 seeded by std::seed_seq{seed,
// L, contact, attempt}); a draw that cannot be placed (a point at rest, a
// sphere overlapping the arm at the start) is drawn again, up to 20 attempts.
// Each placed contact runs at every noise level i (sensors.tau_noise and
// sensors.q_noise, the i-th values of the two lists); case order: link,
// contact, level (fastest). /summary columns: target_link, contact,
// noise_level. At the end the analysis of /summary (analysis/pipeline_study.h)
// is added as /study/pipeline (docs/schema.md).
//
// The study is its text (stored as grid_file): a [pipeline] section
//   contacts = 6                  # random contacts per link (1..1000)
//   seed = 1
//   tau_noise = 0, 0.05, 0.2      # N*m, one value per noise level
//   q_noise = 0, 1e-5, 1e-4       # rad, as many values as tau_noise
// and, in other sections, scenario options applied to every case.
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/pipeline_study.h"
#include "experiments/batch/grid.h"
#include "experiments/io/pipeline_hdf5.h"

namespace lwr {

inline constexpr const char* kPipelineStudy = "pipeline";
inline constexpr std::size_t kPipelineContacts = 6, kPipelineQuickContacts = 1;
inline constexpr int kPipelineAttempts = 20;

struct PipelineSettings {
  std::size_t contacts = kPipelineContacts;
  std::uint32_t seed = 1;
  std::vector<double> tau_noise = {0.0, 0.05, 0.2};  // N*m
  std::vector<double> q_noise = {0.0, 1e-5, 1e-4};   // rad
};

// The built-in study's text; `quick`: kPipelineQuickContacts contact per link.
std::string pipelineStudyText(bool quick);

// The [pipeline] settings of a study text (OptionError naming "source:line").
PipelineSettings pipelineSettings(const std::string& text, const std::string& source);

struct PipelineStudy {
  Grid grid;
  PipelinePlacement placement;
};

// Places the contacts (one obstacle-free run of the base scene) and builds the grid.
PipelineStudy buildPipelineStudy(const std::string& text, const std::string& source);

// After runBatch wrote `output`: its /summary analysed and written to /study/pipeline.
PipelineStudyAnalysis finishPipelineStudy(const std::string& output, const PipelinePlacement& placement);

// The confusion matrices and the per-level scores, as lwr-batch prints them.
void printPipelineStudy(std::FILE* out, const PipelineStudyAnalysis& a, const PipelinePlacement& p);

}  // namespace lwr
