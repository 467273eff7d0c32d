#pragma once
// The claims study's group /study/claims (docs/schema.md, "/study/claims"),
// added to a finished lwr-batch file: the file is copied to FILE.tmp, the
// group written there, and FILE replaced durably (experiments/io/atomic_file.h),
// so FILE is either the batch's file or the complete one with the group.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/claims_analysis.h"

namespace lwr {

// How the scenes were made (experiments/sim/scene_generator.h): stored as
// attributes of /study/claims, the wall time in /timing.
struct ClaimsGeneration {
  std::uint32_t seed = 1;
  std::size_t scenes_requested = 0;
  std::size_t scenes_generated = 0;  // accepted: a feasible scene within the attempts allowed
  long attempts = 0;                 // = scenes_generated + the rejected attempts
  std::vector<std::pair<std::string, long>> rejected;  // attempts rejected, by reason, table order
  double stiffness_min_N_per_m = 1e3, stiffness_max_N_per_m = 1e5;
  double generation_wall_s = 0.0;    // -> /timing claims_scene_generation_s
};

// Throws std::runtime_error naming the file when it cannot be written (the
// file is then left as it was).
void writeClaimsStudy(const std::string& path, const ClaimsAnalysis& analysis, const ClaimsGeneration& gen);

}  // namespace lwr
