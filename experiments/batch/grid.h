#pragma once
// Parameter grids for lwr-batch: an INI file (experiments/scenario/ini.h) that gives
// scenario options (docs/options.md names) a list, a range or a random draw,
// whose product is an ordered set of cases, each built on demand. Syntax (docs/batch.md):
//
//   strategy = relax              # a single value: a fixed override
//   [obstacle]                    # prefixes the names below with "obstacle."
//   stiffness = 1e4, 2e4, 5e4     # a list (scalars: ',' or ';' between values)
//   radius = 0.03:0.01:0.05       # start:step:stop, stop inclusive within half a step
//   damping = linspace(0, 1, 5)   # n >= 1 values from a to b
//   center = 0.38,-0.05,0.56; 0.40,-0.05,0.56   # vectors: ';' between values
//   [grid]
//   invalid = error               # or skip: drop cases that fail validateScenario or the start checks
//   [sample]                      # Monte Carlo: n draws per product cell
//   n = 100
//   seed = 1
//   obstacle.stiffness = uniform(5e3, 2e4)       # full option names here
//   obstacle.center = uniform(0.37,-0.06,0.55; 0.39,-0.04,0.57)
//
// Pseudo-option `paper_test = 1, 2, 3`: the paper's test N (paperTests(),
// test 1 nullspace, tests 2 and 3 relax with their thresholds), applied before every other option.
//
// Case order: the Cartesian product of the varied options, the first varied
// option (in file order) slowest and the last fastest; with [sample], each
// product cell is followed by its n draws (draws fastest). Case i draws from
// std::mt19937_64 seeded with std::seed_seq{seed, i} (i: the index in the full
// enumeration, which is the case index unless `invalid = skip` dropped cases),
// x = a + (b − a)·u, u = (g() >> 11)·2⁻⁵³, one draw per sampled option in file
// order and per component — all portable, never a shared stream.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "experiments/scenario/scenario.h"

namespace lwr {

struct GridCase {
  std::size_t index = 0;  // row of /summary
  std::string name;       // case-0000, ...
  // The varied options and their values as text (as they would be written
  // on the command line), in file order.
  std::vector<std::pair<std::string, std::string>> varied;
  // Run parameters that are not table options (paper_test; scene in the claims study), stored as run
  // attributes and /summary columns.
  std::vector<std::pair<std::string, double>> extra_parameters;
  Scenario scenario;      // validated, scenario.name == name
};

namespace grid {
struct Plan;  // the parsed axes (grid_plan.h)
}

// A parsed grid: its count is computed from the axes and case i is built on
// demand (a mixed-radix index over the varied options), so memory does not
// grow with the number of cases (docs/batch.md, "Large grids"). With
// `invalid = skip` the parser validates every case once and keeps one bit per
// case of the full product (1.25 MB at the cap of 10^7 cases).
class Grid {
 public:
  std::string source;  // file name, or "study <name>"
  std::string text;    // the grid file's text, stored in the HDF5 file
  // Options with more than one value, file order (paper_test included), then
  // the [sample] options.
  std::vector<std::string> varied_options;
  std::vector<std::string> sampled_options;  // the [sample] options, file order

  std::size_t size() const;  // the number of cases
  // Case i (0 <= i < size()), with validateScenario applied (its start checks
  // are run by runScenario, and for every case by checkCases). Thread-safe.
  GridCase at(std::size_t i) const;
  // The pre-pass of a batch: cases first, first + stride, ... each built,
  // validated and start-checked, one at a time (nothing kept per case), in
  // index order; the first invalid one throws OptionError "source: case-0003
  // (values): reason". Nothing to do with `invalid = skip` (the parser did it).
  // `limit`: at most that many cases (lwr-batch --dry-run checks those it lists).
  void checkCases(std::size_t first = 0, std::size_t stride = 1, std::size_t limit = SIZE_MAX) const;
  // Every value of the grid's path options (model.file, model.controller_file), with the option.
  std::vector<std::pair<std::string, std::string>> pathValues() const;

  explicit Grid(std::shared_ptr<const grid::Plan> plan) : plan_(std::move(plan)) {}
  Grid();  // no cases
  // A grid of the given cases (index i, validated, distinct names: caseName(i, n)
  // for the claims study), in that order: studies whose cases are generated
  // rather than a product of options (the claims study,
  // experiments/batch/claims_study.h) and lwrcollision.run_batch's list of scenarios.
  static Grid fromCases(std::string source, std::string text, std::vector<std::string> varied_options,
                        std::vector<GridCase> cases);

 private:
  std::shared_ptr<const grid::Plan> plan_;
};

// Parses a grid and computes its count. Bad input throws OptionError naming
// "source:line" and the allowed range; a grid of more than 10^7 cases is
// refused naming the line that crosses the cap. With `invalid = skip` every
// case is validated here (dropped cases renumber the others); otherwise
// validation is Grid::checkCases. `path`: the grid file's path, against whose
// folder the relative paths of path options resolve (isPathOption; "" for
// built-in studies: the working directory). Every listed model file must load
// (named by its line).
Grid parseGridText(const std::string& text, const std::string& source, const std::string& path = "");
Grid loadGridFile(const std::string& path);
// The text of a grid file (OptionError naming --grid if it cannot be read).
std::string readGridFile(const std::string& path);

// Built-in studies (lwr-batch --study NAME): the grid files
// experiments/studies/<name>.ini, embedded in the binary at build time
// (experiments/CMakeLists.txt), in the order of that list.
std::vector<std::string> builtinStudies();
std::string builtinStudyText(const std::string& name);  // OptionError for an unknown name

// The varied options stored as /summary columns: those stored as doubles
// (double, int, bool options and the pseudo-parameters that are no option:
// paper_test, the claims study's scene); strings and vectors stay run
// attributes only.
std::vector<std::string> summaryParameters(const Grid& grid);

// The root attributes that describe the grid to readers of the file (the
// report), each a list of strings, in this order:
//   varied_options     options with more than one listed value (not [sample]), file order
//   sampled_options    the [sample] options, file order
//   parameter_columns  the /summary columns that are run parameters (summaryParameters)
//   parameter_units    the unit of each of those (docs/options.md; "-" dimensionless)
//   varied_roles       the role of each varied_options entry (docs/options.md: controller,
//                      environment, numerics, report; paper_test: controller)
//   sampled_roles      the role of each sampled_options entry
std::vector<std::pair<std::string, std::vector<std::string>>> gridRootLists(const Grid& grid);
inline constexpr const char* kGridRootLists[] = {"varied_options", "sampled_options", "parameter_columns",
                                                 "parameter_units", "varied_roles", "sampled_roles"};

// "case-" + index zero-padded to max(4, digits of count).
std::string caseName(std::size_t index, std::size_t count);

}  // namespace lwr
