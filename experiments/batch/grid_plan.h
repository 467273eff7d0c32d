#pragma once
// Internal to experiments/batch/: a parsed grid (grid.h) as axes, and case i
// built from them on demand. grid.cpp reads the file into a Plan; grid_cases.cpp
// turns a full index into a case (mixed radix over the varied axes, the last
// fastest, then the [sample] draw), validates cases and keeps, for
// `invalid = skip`, which ones survive.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/batch/grid.h"
#include "experiments/batch/grid_values.h"

namespace lwr::grid {

inline constexpr const char* kPaperTest = "paper_test";
// Beyond this a grid is almost certainly a typo: 10^7 runs of the paper's
// scene take about 29 CPU-days (docs/batch.md, "Large grids").
inline constexpr std::size_t kMaxCases = 10'000'000;

// One varied or fixed option: its values as text, listed or generated
// (a range, linspace()), checked against the option table by the parser.
struct Axis {
  std::string option;
  int line = 0;
  std::vector<std::string> values;  // listed values (empty when generated)
  bool generated = false;
  Sequence sequence;                // generated values
  std::size_t size() const { return generated ? sequence.size() : values.size(); }
  std::string value(std::size_t k) const { return generated ? sequence.at(k) : values[k]; }
};

// A [sample] option: lower and upper bound per component (one for scalars,
// or a broadcast vector given one).
struct SampleAxis {
  std::string option;
  int line = 0;
  std::vector<double> lo, hi;
};

// The cases kept by `invalid = skip`: one bit per case of the full
// enumeration, and the number of kept cases before each block of 512 bits,
// so that the k-th kept case is found by a binary search and a popcount walk.
class KeptCases {
 public:
  void push(bool kept);
  std::size_t count() const { return count_; }
  std::size_t fullIndex(std::size_t k) const;  // the full index of the k-th kept case

 private:
  std::vector<std::uint64_t> bits_;
  std::vector<std::uint64_t> rank_;  // kept cases before block b (512 bits = 8 words)
  std::size_t size_ = 0, count_ = 0;
};

struct Plan {
  std::string source;
  std::vector<Axis> axes;              // file order, fixed and varied
  std::vector<std::size_t> varied;     // indices into axes of those with more than one value
  std::vector<SampleAxis> samples;
  std::uint64_t sample_n = 1;
  std::uint64_t seed = 0;
  bool skip_invalid = false;
  std::size_t full_count = 0;          // the full enumeration: cells * draws per cell
  bool skipping = false;               // kept holds the survivors of invalid = skip
  KeptCases kept;
  // Grid::fromCases: cases given one by one (the claims study's scenes), used
  // instead of the axes; small by construction (3 per generated scene).
  bool listed = false;
  std::vector<GridCase> cases;
};

// Computes plan.full_count, refusing more than kMaxCases (naming the line).
void countCases(Plan& plan);
// Case `full` of the full enumeration, named and indexed as case `index` of
// `count`, not validated.
GridCase buildCase(const Plan& plan, std::size_t full, std::size_t index, std::size_t count);
// With invalid = skip: validates every case once and fills plan.kept.
void keepValidCases(Plan& plan);

}  // namespace lwr::grid
