#pragma once
// lwr-batch --study claims (docs/studies.md, "The paper's claims across random
// scenes"; docs/batch.md): the paper's three tests (paper_test 1, 2, 3, as
// lwr-sim --test 1/2/3) on seeded random feasible scenes
// (experiments/sim/scene_generator.h), each scene with its own obstacle
// stiffness, log-uniform in [stiffness_min, stiffness_max]. The scenes are
// generated first; their 3 cases each are then an explicit Grid (case 3 s + t − 1
// is test t of the s-th generated scene) run by runBatch like any grid:
// workers, parts, --resume and --jobs bit-identity are the batch's. The
// /summary columns are `scene` (the generator's index), `paper_test` and
// `obstacle.stiffness`. At the end the analysis (analysis/claims_analysis.h)
// of the file's /summary is added as /study/claims (docs/schema.md).
//
// The study is its text (stored as grid_file): a [claims] section
//   scenes = 200          # scenes requested (1..100000)
//   seed = 1              # the generator's seed: scene i is lwr-scene-search --random's scene i
//   stiffness_min = 1e3   # N/m
//   stiffness_max = 1e5   # N/m, >= stiffness_min
// and, in other sections, scenario options applied to every scene before
// generation (e.g. the [checks] lines of --strict).
#include <cstdint>
#include <cstdio>
#include <string>

#include "analysis/claims_analysis.h"
#include "experiments/batch/batch_runner.h"
#include "experiments/batch/grid.h"
#include "experiments/io/claims_hdf5.h"

namespace lwr {

inline constexpr const char* kClaimsStudy = "claims";
inline constexpr std::size_t kClaimsScenes = 200, kClaimsQuickScenes = 6;

struct ClaimsSettings {
  std::size_t scenes = kClaimsScenes;
  std::uint32_t seed = 1;
  double stiffness_min = 1e3, stiffness_max = 1e5;  // N/m
};

// The built-in study's text; `quick`: kClaimsQuickScenes scenes.
std::string claimsStudyText(bool quick);

// The [claims] settings of a study text (OptionError naming "source:line"
// for a bad value or an unknown setting).
ClaimsSettings claimsSettings(const std::string& text, const std::string& source);

// Scene `scene`'s stiffness: 10^(log10 lo + u (log10 hi − log10 lo)), u from
// std::mt19937_64 seeded by std::seed_seq{seed, scene, 1} (its own stream,
// apart from the generator's {seed, scene}), u = (g() >> 11) 2^-53.
double claimsStiffness(std::uint32_t seed, std::size_t scene, double lo, double hi);

struct ClaimsStudy {
  Grid grid;
  ClaimsGeneration generation;
};

// Generates the scenes on `threads` threads and builds the grid of their
// cases; `source` names the text in messages ("study claims").
ClaimsStudy buildClaimsStudy(const std::string& text, const std::string& source, unsigned threads);

// After runBatch wrote `output`: the analysis of its /summary, written to
// its /study/claims. Throws std::runtime_error when the file cannot be read
// or written.
ClaimsAnalysis finishClaimsStudy(const std::string& output, const ClaimsGeneration& gen);

// The generation counts, the shares and the ratios, as lwr-batch prints them.
void printClaims(std::FILE* out, const ClaimsAnalysis& a, const ClaimsGeneration& gen);

}  // namespace lwr
