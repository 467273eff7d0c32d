// Grid expansion (grid.h): the lines of the file (read by the one INI reader,
// experiments/scenario/ini.h) become axes, the axes' product becomes cases.
#include "experiments/batch/grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "experiments/batch/grid_values.h"
#include "experiments/scenario/ini.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/start_checks.h"
#include "model/lwr_parameters.h"

namespace lwr {
namespace {

// Beyond this a grid is almost certainly a typo (and would not fit in memory).
constexpr std::size_t kMaxCases = 10'000'000;
constexpr const char* kPaperTest = "paper_test";

// One `key = value` line with its grid meaning.
struct Line {
  int number = 0;
  std::string key, value;  // key with its section prefix ([grid], [sample]: none)
  std::string section;
};

// One varied or fixed option: its values as text, each already checked
// against the option table.
struct Axis {
  std::string option;
  int line = 0;
  std::vector<std::string> values;
};

// A [sample] option: lower and upper bound per component (one for scalars,
// or a broadcast vector given one).
struct SampleAxis {
  std::string option;
  int line = 0;
  const OptionSpec* spec = nullptr;
  std::vector<double> lo, hi;
};

// The grid's lines, read from the INI entries: [grid] and [sample] hold
// directives and full option names; other sections prefix their names, as
// in lwr-sim's INI files.
std::vector<Line> gridLines(const std::string& text, const std::string& source) {
  std::vector<Line> lines;
  std::set<std::string> seen;
  for (const IniEntry& e : parseIni(text, source)) {
    Line l;
    l.number = e.line;
    l.section = e.section;
    const bool own = e.section.empty() || e.section == "grid" || e.section == "sample";
    l.key = own ? e.name : e.section + "." + e.name;
    l.value = e.value;
    // Options share one namespace whatever the section ([obstacle] stiffness
    // is obstacle.stiffness), so an option cannot be both listed and sampled.
    const bool setting = e.section == "grid" || (e.section == "sample" && (e.name == "n" || e.name == "seed"));
    if (!seen.insert(setting ? e.section + "|" + l.key : l.key).second)
      throw OptionError(source + ":" + std::to_string(e.line) + ": '" + l.key + "' given twice");
    lines.push_back(std::move(l));
  }
  return lines;
}

// The lines of a grid file, checked and turned into axes.
class Parser {
 public:
  Parser(const std::string& text, const std::string& source, const std::string& path)
      : source_(source), path_(path) {
    for (const Line& l : gridLines(text, source)) handle(l);
    checkModelFiles();
  }

  std::string source_;
  std::string path_;  // the grid file's path ("" for a built-in study): relative paths resolve against its folder
  std::vector<Axis> axes_;
  std::vector<SampleAxis> samples_;
  std::uint64_t sample_n_ = 1;
  std::uint64_t seed_ = 0;
  bool skip_invalid_ = false;

 private:
  std::string where(const Line& l) const { return source_ + ":" + std::to_string(l.number); }

  [[noreturn]] void fail(const Line& l, const std::string& message) const {
    throw OptionError(where(l) + ": " + message);
  }

  grid::ValueLine valueLine(const Line& l) const { return {where(l), l.key, l.value}; }

  void handle(const Line& l) {
    if (l.section == "grid") return gridDirective(l);
    if (l.section == "sample") return sampleLine(l);
    if (l.value.empty()) fail(l, l.key + ": empty value");
    if (l.key == kPaperTest) return paperTestLine(l);
    const OptionSpec* spec = optionSpec(l);
    Axis axis{l.key, l.number, {}};
    for (std::string v : valuesOf(*spec, l)) {
      if (isPathOption(l.key) && !path_.empty()) v = resolveIniPath(v, path_);
      parseOptionValue(*spec, v, where(l) + ": " + l.key);
      axis.values.push_back(v);
    }
    if (axis.values.empty()) fail(l, l.key + ": empty list");
    axes_.push_back(std::move(axis));
  }

  const OptionSpec* optionSpec(const Line& l) const {
    if (l.key == "name") fail(l, "'name' is set by lwr-batch (case-0000, ...); it cannot be given in a grid");
    const OptionSpec* spec = findOption(l.key);
    if (!spec) fail(l, "unknown option '" + l.key + "'; allowed: the options of docs/options.md (lwr-sim --help)");
    return spec;
  }

  // Every listed model file loads as the runner will load it (with each
  // listed controller dynamics set), before any case runs, naming its line.
  void checkModelFiles() const {
    std::vector<std::string> sets = {ModelConfig{}.controller_dynamics};
    for (const Axis& a : axes_)
      if (a.option == "model.controller_dynamics") sets = a.values;
    for (const Axis& a : axes_) {
      if (!isPathOption(a.option)) continue;
      const bool plant = a.option == "model.file";
      for (const std::string& file : a.values) {
        if (file.empty()) continue;
        for (const std::string& set : plant ? std::vector<std::string>{"recommended"} : sets) {
          LoadOptions load;
          load.dynamics_set = set;
          load.allow_physically_inconsistent = !plant;
          try {
            loadLwrParameters(file, load);
          } catch (const ParameterError& e) {
            throw OptionError(source_ + ":" + std::to_string(a.line) + ": " + a.option + ": " + e.what());
          }
        }
      }
    }
  }

  void gridDirective(const Line& l) {
    if (l.key != "invalid") fail(l, "unknown [grid] setting '" + l.key + "'; allowed: invalid");
    if (l.value != "error" && l.value != "skip") fail(l, "invalid = '" + l.value + "'; allowed: error, skip");
    skip_invalid_ = l.value == "skip";
  }

  void paperTestLine(const Line& l) {
    Axis axis{kPaperTest, l.number, {}};
    for (const std::string& v : grid::listValues(valueLine(l), false)) {
      if (v != "1" && v != "2" && v != "3") fail(l, "paper_test: '" + v + "' is not allowed; allowed: 1, 2, 3");
      axis.values.push_back(v);
    }
    axes_.push_back(std::move(axis));
  }

  // Integer settings of [sample] (n, seed).
  std::uint64_t sampleInteger(const Line& l, double min, double max) const {
    double v = 0.0;
    if (!grid::parseFinite(l.value, v) || v != std::trunc(v) || v < min || v > max)
      fail(l, "[sample] " + l.key + " = '" + l.value + "'; allowed: an integer in [" + grid::exactText(min) + ", " +
                  grid::exactText(max) + "]");
    return static_cast<std::uint64_t>(v);
  }

  void sampleLine(const Line& l) {
    if (l.key == "n") {
      sample_n_ = sampleInteger(l, 1, 1e6);
      return;
    }
    if (l.key == "seed") {
      seed_ = sampleInteger(l, 0, 4294967295.0);  // one std::seed_seq word
      return;
    }
    const OptionSpec* spec = optionSpec(l);
    if (spec->type != OptionType::Double && spec->type != OptionType::DoubleVector)
      fail(l, l.key + ": uniform() samples double and vector options only");
    const grid::UniformBounds b =
        grid::uniformBounds(valueLine(l), spec->type == OptionType::DoubleVector, [&](const std::string& bound) {
          parseOptionValue(*spec, bound, where(l) + ": " + l.key);
        });
    samples_.push_back(SampleAxis{l.key, l.number, spec, b.lo, b.hi});
  }

  std::vector<std::string> valuesOf(const OptionSpec& spec, const Line& l) const {
    const bool numeric = spec.type == OptionType::Double || spec.type == OptionType::Int;
    const bool is_linspace = l.value.rfind("linspace(", 0) == 0;
    const bool is_range = numeric && l.value.find(':') != std::string::npos;
    if (is_linspace && !numeric)
      fail(l, l.key + ": ranges and linspace() apply to double and int options; list vector values with ';'");
    if (is_linspace) return grid::linspaceValues(valueLine(l), kMaxCases);
    if (is_range) return grid::rangeValues(valueLine(l), kMaxCases);
    return grid::listValues(valueLine(l), spec.type == OptionType::DoubleVector);
  }
};

// The cases of a parsed grid, in the order of grid.h.
class Expander {
 public:
  explicit Expander(const Parser& p) : p_(p) {
    for (const Axis& a : p_.axes_)
      if (a.values.size() > 1) varied_.push_back(&a);
  }

  Grid expand(const std::string& text) const {
    Grid grid;
    grid.source = p_.source_;
    grid.text = text;
    for (const Axis* a : varied_) grid.varied_options.push_back(a->option);
    for (const SampleAxis& s : p_.samples_) {
      grid.varied_options.push_back(s.option);
      grid.sampled_options.push_back(s.option);
    }
    grid.cases = cases();
    for (std::size_t i = 0; i < grid.cases.size(); ++i) {
      grid.cases[i].index = i;
      grid.cases[i].name = caseName(i, grid.cases.size());
      grid.cases[i].scenario.name = grid.cases[i].name;
    }
    if (grid.cases.empty()) throw OptionError(p_.source_ + ": every case of the grid is invalid (invalid = skip)");
    return grid;
  }

 private:
  [[noreturn]] void tooMany(int line) const {
    throw OptionError(p_.source_ + ":" + std::to_string(line) + ": the grid has more than 10000000 cases");
  }

  std::vector<GridCase> cases() const {
    const std::size_t per_cell = p_.samples_.empty() ? 1 : p_.sample_n_;
    std::size_t cells = 1;
    for (const Axis* a : varied_) {
      if (cells > kMaxCases / a->values.size()) tooMany(a->line);
      cells *= a->values.size();
    }
    if (cells > kMaxCases / per_cell) tooMany(p_.samples_.front().line);
    const std::size_t total = cells * per_cell;
    std::vector<GridCase> out;
    out.reserve(total);
    std::vector<std::size_t> digit(varied_.size(), 0);
    for (std::size_t cell = 0; cell < cells; ++cell) {
      // Mixed-radix digits, the last varied option fastest.
      std::size_t rest = cell;
      for (std::size_t k = varied_.size(); k-- > 0;) {
        digit[k] = rest % varied_[k]->values.size();
        rest /= varied_[k]->values.size();
      }
      for (std::size_t j = 0; j < per_cell; ++j) {
        GridCase c = makeCase(digit, cell * per_cell + j);
        if (validate(c, total)) out.push_back(std::move(c));
      }
    }
    return out;
  }

  // The value of axis `a` in the product cell with these digits.
  const std::string& valueOf(const Axis& a, const std::vector<std::size_t>& digit) const {
    const std::size_t k = indexOf(&a);
    return k < varied_.size() ? a.values[digit[k]] : a.values.front();
  }

  GridCase makeCase(const std::vector<std::size_t>& digit, std::size_t i) const {
    GridCase c;
    c.index = i;
    Scenario s;
    // paper_test first, so that the options below can still override it.
    for (const Axis& a : p_.axes_) {
      if (a.option != kPaperTest) continue;
      const std::string& v = valueOf(a, digit);
      const int test = std::stoi(v);
      require(test >= 1 && test <= 3, "grid: paper_test '" + v + "' passed paperTestLine");
      s = paperTests(s)[static_cast<std::size_t>(test - 1)];
      c.extra_parameters.emplace_back(kPaperTest, static_cast<double>(test));
    }
    for (const Axis& a : p_.axes_) {
      const std::string& v = valueOf(a, digit);
      if (indexOf(&a) < varied_.size()) c.varied.emplace_back(a.option, v);
      if (a.option != kPaperTest) setOption(s, a.option, v);
    }
    if (!p_.samples_.empty()) draw(i, c, s);
    c.scenario = s;
    return c;
  }

  // Case i's draws: its own stream, one draw per sampled option and component.
  void draw(std::size_t i, GridCase& c, Scenario& s) const {
    std::seed_seq seq{static_cast<std::uint32_t>(p_.seed_), static_cast<std::uint32_t>(i)};
    std::mt19937_64 gen(seq);
    for (const SampleAxis& a : p_.samples_) {
      std::string text;
      for (std::size_t comp = 0; comp < a.lo.size(); ++comp) {
        // Our own uniform map: std::uniform_real_distribution differs between libraries.
        const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;
        const double x = a.lo[comp] + (a.hi[comp] - a.lo[comp]) * u;
        text += (comp ? "," : "") + grid::exactText(x);
      }
      c.varied.emplace_back(a.option, text);
      setOption(s, a.option, text);
    }
  }

  std::size_t indexOf(const Axis* a) const {
    for (std::size_t k = 0; k < varied_.size(); ++k)
      if (varied_[k] == a) return k;
    return varied_.size();
  }

  // Every case is checked before anything runs, its options and its start
  // (experiments/sim/start_checks.h): a grid fails at once, not after hours,
  // and names the case and its values.
  bool validate(GridCase& c, std::size_t total) const {
    try {
      validateScenario(c.scenario);
      start_checker_.check(c.scenario);
      return true;
    } catch (const OptionError& e) {
      if (p_.skip_invalid_) return false;
      std::string values;
      for (const auto& [k, v] : c.varied) values += (values.empty() ? "" : ", ") + k + " = " + v;
      // Named as it would be without skipping: the case count is the full product.
      throw OptionError(p_.source_ + ": " + caseName(c.index, total) + (values.empty() ? "" : " (" + values + ")") +
                        ": " + e.what() + " (or set invalid = skip under [grid] to drop such cases)");
    }
  }

  const Parser& p_;
  std::vector<const Axis*> varied_;
  mutable StartChecker start_checker_;  // models and verdicts shared by the cases
};

}  // namespace

std::string caseName(std::size_t index, std::size_t count) {
  const int width = std::max<int>(4, static_cast<int>(std::to_string(count).size()));
  std::string digits = std::to_string(index);
  return "case-" + std::string(static_cast<std::size_t>(std::max<int>(0, width - static_cast<int>(digits.size()))), '0') +
         digits;
}

Grid parseGridText(const std::string& text, const std::string& source, const std::string& path) {
  const Parser parser(text, source, path);
  return Expander(parser).expand(text);
}

std::string readGridFile(const std::string& path) {
  if (existsNotRegular(path)) throw OptionError("--grid: " + regularFileProblem(path) + "; allowed: a regular file");
  std::ifstream in(path);
  if (!in) throw OptionError("--grid: cannot read '" + path + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

Grid loadGridFile(const std::string& path) { return parseGridText(readGridFile(path), path, path); }

std::vector<std::string> summaryParameters(const Grid& grid) {
  std::vector<std::string> out;
  for (const std::string& name : grid.varied_options) {
    if (name == kPaperTest) {
      out.push_back(name);
      continue;
    }
    const OptionSpec* spec = findOption(name);
    if (spec && (spec->type == OptionType::Double || spec->type == OptionType::Int || spec->type == OptionType::Bool))
      out.push_back(name);
  }
  return out;
}

namespace {

// The role column of docs/options.md; paper_test picks the strategy and the monitor's
// thresholds of the paper's tests (the scene is the same), a controller choice.
std::vector<std::string> optionRoles(const std::vector<std::string>& names) {
  std::vector<std::string> roles;
  for (const std::string& name : names) {
    const OptionSpec* spec = findOption(name);
    roles.push_back(spec ? spec->role : "controller");
  }
  return roles;
}

}  // namespace

std::vector<std::pair<std::string, std::vector<std::string>>> gridRootLists(const Grid& grid) {
  std::vector<std::string> listed, units;
  for (const std::string& name : grid.varied_options)
    if (std::find(grid.sampled_options.begin(), grid.sampled_options.end(), name) == grid.sampled_options.end())
      listed.push_back(name);
  const std::vector<std::string> columns = summaryParameters(grid);
  for (const std::string& name : columns) {
    const OptionSpec* spec = findOption(name);
    units.push_back(spec ? spec->unit : "-");  // paper_test: a test number
  }
  return {{kGridRootLists[0], listed},
          {kGridRootLists[1], grid.sampled_options},
          {kGridRootLists[2], columns},
          {kGridRootLists[3], units},
          {kGridRootLists[4], optionRoles(listed)},
          {kGridRootLists[5], optionRoles(grid.sampled_options)}};
}

}  // namespace lwr
