// The cases of a parsed grid (grid_plan.h), built one at a time from their
// index: nothing is kept per case except, with `invalid = skip`, one bit.
#include <algorithm>
#include <random>
#include <set>

#include "experiments/batch/grid_plan.h"
#include "experiments/scenario/options.h"
#include "experiments/scenario/robot_defaults.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/start_checks.h"

namespace lwr {
namespace grid {
namespace {

std::size_t perCell(const Plan& p) { return p.samples.empty() ? 1 : static_cast<std::size_t>(p.sample_n); }

// Case `full`'s draws: its own stream, one draw per sampled option and component.
void draw(const Plan& p, std::size_t full, GridCase& c, Scenario& s) {
  std::seed_seq seq{static_cast<std::uint32_t>(p.seed), static_cast<std::uint32_t>(full)};
  std::mt19937_64 gen(seq);
  for (const SampleAxis& a : p.samples) {
    std::string text;
    for (std::size_t comp = 0; comp < a.lo.size(); ++comp) {
      // Our own uniform map: std::uniform_real_distribution differs between libraries.
      const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
      const double x = a.lo[comp] + (a.hi[comp] - a.lo[comp]) * u;
      text += (comp ? "," : "") + exactText(x);
    }
    c.varied.emplace_back(a.option, text);
    setOption(s, a.option, text);
  }
}

// The case named as it would be without skipping (the count is the full
// product), with its values and the reason.
OptionError caseError(const Plan& p, const GridCase& c, std::size_t full, const std::string& reason) {
  std::string values;
  for (const auto& [k, v] : c.varied) values += (values.empty() ? "" : ", ") + k + " = " + v;
  // Listed cases (Grid::fromCases) carry their own names and have no [grid] section.
  return OptionError(p.source + ": " + (p.listed ? c.name : caseName(full, p.full_count)) +
                     (values.empty() ? "" : " (" + values + ")") + ": " + reason +
                     (p.listed ? "" : " (or set invalid = skip under [grid] to drop such cases)"));
}

// validateScenario and the start checks (experiments/sim/start_checks.h) of
// one case; the reason it fails, or "".
std::string invalidity(GridCase& c, StartChecker& checker) {
  try {
    validateScenario(c.scenario);
    checker.check(c.scenario);
    return "";
  } catch (const OptionError& e) {
    return e.what();
  }
}

}  // namespace

void KeptCases::push(bool kept) {
  if (size_ % 64 == 0) bits_.push_back(0);
  if (size_ % 512 == 0) rank_.push_back(count_);
  if (kept) {
    bits_.back() |= std::uint64_t{1} << (size_ % 64);
    ++count_;
  }
  ++size_;
}

std::size_t KeptCases::fullIndex(std::size_t k) const {
  require(k < count_, "grid: kept case " + std::to_string(k) + " of " + std::to_string(count_));
  // The last block with fewer than k + 1 kept cases before it holds the k-th.
  const auto block = static_cast<std::size_t>(std::upper_bound(rank_.begin(), rank_.end(), k) - rank_.begin()) - 1;
  std::size_t rest = k - rank_[block];
  for (std::size_t w = block * 8;; ++w) {
    const auto ones = static_cast<std::size_t>(__builtin_popcountll(bits_[w]));
    if (rest >= ones) {
      rest -= ones;
      continue;
    }
    std::uint64_t word = bits_[w];
    for (std::size_t r = 0; r < rest; ++r) word &= word - 1;  // drop the lowest set bits
    return w * 64 + static_cast<std::size_t>(__builtin_ctzll(word));
  }
}

void countCases(Plan& p) {
  auto tooMany = [&](int line) {
    throw OptionError(p.source + ":" + std::to_string(line) + ": the grid has more than " +
                      std::to_string(kMaxCases) + " cases; allowed: at most " + std::to_string(kMaxCases) +
                      " (docs/batch.md, \"Large grids\": split the study)");
  };
  std::size_t cells = 1;
  for (const std::size_t k : p.varied) {
    if (cells > kMaxCases / p.axes[k].size()) tooMany(p.axes[k].line);
    cells *= p.axes[k].size();
  }
  if (cells > kMaxCases / perCell(p)) tooMany(p.samples.front().line);
  p.full_count = cells * perCell(p);
}

GridCase buildCase(const Plan& p, std::size_t full, std::size_t index, std::size_t count) {
  // Mixed-radix digits of the product cell, the last varied option fastest.
  std::vector<std::size_t> digit(p.axes.size(), 0);
  std::size_t rest = full / perCell(p);
  for (std::size_t k = p.varied.size(); k-- > 0;) {
    const std::size_t radix = p.axes[p.varied[k]].size();
    digit[p.varied[k]] = rest % radix;
    rest /= radix;
  }
  GridCase c;
  c.index = index;
  c.name = caseName(index, count);
  // The case's robot first: its defaults (experiments/scenario/robot_defaults.h)
  // lie under paper_test and every value of the grid.
  std::string robot;
  for (std::size_t k = 0; k < p.axes.size(); ++k)
    if (p.axes[k].option == "model.robot") robot = p.axes[k].value(digit[k]);
  Scenario s = robotScenario(robot);
  // paper_test first, so that the options below can still override it.
  for (std::size_t k = 0; k < p.axes.size(); ++k) {
    if (p.axes[k].option != kPaperTest) continue;
    const std::string v = p.axes[k].value(digit[k]);
    const int test = std::stoi(v);
    require(test >= 1 && test <= 3, "grid: paper_test '" + v + "' passed paperTestLine");
    s = paperTests(s)[static_cast<std::size_t>(test - 1)];
    c.extra_parameters.emplace_back(kPaperTest, static_cast<double>(test));
  }
  for (std::size_t k = 0; k < p.axes.size(); ++k) {
    const Axis& a = p.axes[k];
    const std::string v = a.value(digit[k]);
    if (a.size() > 1) c.varied.emplace_back(a.option, v);
    if (a.option != kPaperTest) setOption(s, a.option, v);
  }
  if (!p.samples.empty()) draw(p, full, c, s);
  s.name = c.name;
  c.scenario = std::move(s);
  return c;
}

void keepValidCases(Plan& p) {
  StartChecker checker;  // models and path verdicts shared by the cases
  for (std::size_t full = 0; full < p.full_count; ++full) {
    GridCase c = buildCase(p, full, full, p.full_count);
    p.kept.push(invalidity(c, checker).empty());
  }
  if (p.kept.count() == 0) throw OptionError(p.source + ": every case of the grid is invalid (invalid = skip)");
  p.skipping = true;
}

}  // namespace grid

Grid::Grid() : plan_(std::make_shared<const grid::Plan>()) {}

Grid Grid::fromCases(std::string source, std::string text, std::vector<std::string> varied_options,
                     std::vector<GridCase> cases) {
  auto plan = std::make_shared<grid::Plan>();
  plan->source = source;
  plan->listed = true;
  std::set<std::string> names;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    require(cases[i].index == i && cases[i].scenario.name == cases[i].name,
            "Grid::fromCases: case " + std::to_string(i) + " is not numbered in order");
    require(names.insert(cases[i].name).second, "Grid::fromCases: the name '" + cases[i].name + "' is given twice");
  }
  plan->full_count = cases.size();
  plan->cases = std::move(cases);
  Grid grid(std::move(plan));
  grid.source = std::move(source);
  grid.text = std::move(text);
  grid.varied_options = std::move(varied_options);
  return grid;
}

std::size_t Grid::size() const {
  if (plan_->listed) return plan_->cases.size();
  return plan_->skipping ? plan_->kept.count() : plan_->full_count;
}

GridCase Grid::at(std::size_t i) const {
  require(i < size(), "grid: case " + std::to_string(i) + " of " + std::to_string(size()));
  if (plan_->listed) return plan_->cases[i];  // validated by whoever listed them
  const std::size_t full = plan_->skipping ? plan_->kept.fullIndex(i) : i;
  GridCase c = grid::buildCase(*plan_, full, i, size());
  try {
    validateScenario(c.scenario);
  } catch (const OptionError& e) {
    throw grid::caseError(*plan_, c, full, e.what());
  }
  return c;
}

void Grid::checkCases(std::size_t first, std::size_t stride, std::size_t limit) const {
  if (plan_->skipping) return;  // every kept case passed at parse time
  StartChecker checker;
  for (std::size_t i = first, n = 0; i < size() && n < limit; i += stride, ++n) {
    GridCase c = plan_->listed ? plan_->cases[i] : grid::buildCase(*plan_, i, i, size());
    const std::string reason = grid::invalidity(c, checker);
    if (!reason.empty()) throw grid::caseError(*plan_, c, i, reason);
  }
}

std::vector<std::pair<std::string, std::string>> Grid::pathValues() const {
  std::vector<std::pair<std::string, std::string>> out;
  if (plan_->listed) {  // every value the cases use, once each, in case order
    for (const GridCase& c : plan_->cases)
      for (const auto& value : {std::pair<std::string, std::string>{"model.file", c.scenario.model.file},
                                {"model.controller_file", c.scenario.model.controller_file}})
        if (std::find(out.begin(), out.end(), value) == out.end()) out.push_back(value);
    return out;
  }
  for (const char* option : {"model.file", "model.controller_file"}) {
    const auto axis = std::find_if(plan_->axes.begin(), plan_->axes.end(),
                                   [&](const grid::Axis& a) { return a.option == option; });
    if (axis == plan_->axes.end()) out.emplace_back(option, "");
    else
      for (const std::string& v : axis->values) out.emplace_back(option, v);
  }
  return out;
}

}  // namespace lwr
