#pragma once
// The pipeline study's group /study/pipeline (docs/schema.md, "/study/pipeline"),
// added to a finished lwr-batch file the way /study/claims is
// (experiments/io/claims_hdf5.h): FILE is either the batch's file or the
// complete one with the group.
#include <array>
#include <cstdint>
#include <string>

#include "analysis/pipeline_study.h"

namespace lwr {

// How the contacts were placed (experiments/batch/pipeline_study.h).
struct PipelinePlacement {
  std::uint32_t seed = 1;
  std::size_t contacts_per_link = 0;
  std::array<double, 7> placed{}, failed{};  // per link 1..7: contacts placed, not placed within the attempts
};

// Throws std::runtime_error naming the file when it cannot be written (left as it was).
void writePipelineStudy(const std::string& path, const PipelineStudyAnalysis& analysis, const PipelinePlacement& p);

}  // namespace lwr
