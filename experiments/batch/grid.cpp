#include "experiments/batch/grid.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <variant>

#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"

namespace lwr {
namespace {

// Beyond this a grid is almost certainly a typo (and would not fit in memory).
constexpr std::size_t kMaxCases = 10'000'000;
constexpr const char* kPaperTest = "paper_test";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitOn(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  while (true) {
    const auto pos = s.find(sep, start);
    out.push_back(trim(s.substr(start, pos == std::string::npos ? std::string::npos : pos - start)));
    if (pos == std::string::npos) return out;
    start = pos + 1;
  }
}

bool parseDouble(const std::string& text, double& v) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

// Shortest %.{p}g text that reads back as exactly v: what the user would
// have typed, and lossless (p = 17 always round-trips).
std::string exactText(double v) {
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// A generated range value: the shortest decimal within 1e-12 (relative to the
// range's scale) of a + k·step, so 0:0.1:0.3 gives 0.3, not 0.30000000000000004.
std::string rangeText(double v, double scale) {
  char buf[40];
  for (int p = 1; p <= 15; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::fabs(std::strtod(buf, nullptr) - v) <= 1e-12 * scale) return buf;
  }
  return exactText(v);
}

struct Line {
  int number = 0;
  std::string key, value;  // key with its section prefix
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

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  Grid parse() {
    for (const Line& l : readLines()) handle(l);
    return expand();
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw OptionError(source_ + ":" + std::to_string(line) + ": " + message);
  }

  std::vector<Line> readLines() const {
    std::vector<Line> lines;
    std::istringstream in(text_);
    std::string raw, section;
    int number = 0;
    std::set<std::string> seen;
    while (std::getline(in, raw)) {
      ++number;
      const std::string s = trim(raw.substr(0, raw.find('#')));  // '#' starts a comment anywhere
      if (s.empty()) continue;
      if (s.front() == '[') {
        if (s.back() != ']' || s.size() < 3) fail(number, "malformed section header '" + s + "'");
        section = trim(s.substr(1, s.size() - 2));
        continue;
      }
      const auto eq = s.find('=');
      if (eq == std::string::npos) fail(number, "expected 'name = value', got '" + s + "'");
      Line l;
      l.number = number;
      l.section = section;
      const std::string key = trim(s.substr(0, eq));
      if (key.empty()) fail(number, "missing option name before '='");
      // [grid] and [sample] hold directives and full option names; other
      // sections prefix their names, as in lwr-sim's INI files.
      l.key = (section.empty() || section == "grid" || section == "sample") ? key : section + "." + key;
      l.value = trim(s.substr(eq + 1));
      // Options share one namespace whatever the section ([obstacle] stiffness
      // is obstacle.stiffness), so an option cannot be both listed and sampled.
      const bool setting = section == "grid" || (section == "sample" && (key == "n" || key == "seed"));
      if (!seen.insert(setting ? section + "|" + l.key : l.key).second) fail(number, "'" + l.key + "' given twice");
      lines.push_back(std::move(l));
    }
    return lines;
  }

  void handle(const Line& l) {
    if (l.section == "grid") return gridDirective(l);
    if (l.section == "sample") return sampleLine(l);
    if (l.value.empty()) fail(l.number, l.key + ": empty value");
    if (l.key == kPaperTest) return paperTestLine(l);
    const OptionSpec* spec = optionSpec(l);
    Axis axis{l.key, l.number, {}};
    for (const std::string& v : valuesOf(*spec, l)) {
      parseOptionValue(*spec, v, source_ + ":" + std::to_string(l.number) + ": " + l.key);
      axis.values.push_back(v);
    }
    if (axis.values.empty()) fail(l.number, l.key + ": empty list");
    axes_.push_back(std::move(axis));
  }

  const OptionSpec* optionSpec(const Line& l) const {
    if (l.key == "name") fail(l.number, "'name' is set by lwr-batch (case-0000, ...); it cannot be given in a grid");
    const OptionSpec* spec = findOption(l.key);
    if (!spec) fail(l.number, "unknown option '" + l.key + "'; allowed: the options of docs/options.md (lwr-sim --help)");
    return spec;
  }

  void gridDirective(const Line& l) {
    if (l.key != "invalid") fail(l.number, "unknown [grid] setting '" + l.key + "'; allowed: invalid");
    if (l.value != "error" && l.value != "skip")
      fail(l.number, "invalid = '" + l.value + "'; allowed: error, skip");
    skip_invalid_ = l.value == "skip";
  }

  void paperTestLine(const Line& l) {
    Axis axis{kPaperTest, l.number, {}};
    for (const std::string& v : splitList(l.value, false, l)) {
      if (v != "1" && v != "2" && v != "3") fail(l.number, "paper_test: '" + v + "' is not allowed; allowed: 1, 2, 3");
      axis.values.push_back(v);
    }
    axes_.push_back(std::move(axis));
  }

  // Integer settings of [sample] (n, seed).
  std::uint64_t sampleInteger(const Line& l, double min, double max) const {
    double v = 0.0;
    if (!parseDouble(l.value, v) || v != std::trunc(v) || v < min || v > max)
      fail(l.number, "[sample] " + l.key + " = '" + l.value + "'; allowed: an integer in [" + exactText(min) + ", " +
                         exactText(max) + "]");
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
    const std::string where = l.key + ": ";
    if (spec->type != OptionType::Double && spec->type != OptionType::DoubleVector)
      fail(l.number, where + "uniform() samples double and vector options only");
    const std::string v = l.value;
    if (v.rfind("uniform(", 0) != 0 || v.back() != ')')
      fail(l.number, where + "expected uniform(a, b) (vectors: uniform(a1,a2,...; b1,b2,...)), got '" + v + "'");
    const std::string inner = v.substr(8, v.size() - 9);
    std::vector<std::string> bounds;
    const bool vector = spec->type == OptionType::DoubleVector;
    if (vector) {
      bounds = splitOn(inner, ';');
    } else {
      bounds = splitOn(inner, ',');
    }
    if (bounds.size() != 2) fail(l.number, where + "uniform() takes two bounds, got '" + inner + "'");
    SampleAxis axis{l.key, l.number, spec, {}, {}};
    for (int b = 0; b < 2; ++b) {
      std::vector<double>& out = b == 0 ? axis.lo : axis.hi;
      for (const std::string& c : vector ? splitOn(bounds[b], ',') : std::vector<std::string>{bounds[b]}) {
        double x = 0.0;
        if (!parseDouble(c, x)) fail(l.number, where + "'" + c + "' is not a finite number");
        out.push_back(x);
      }
      // Both bounds must themselves be allowed values (the range is convex).
      parseOptionValue(*spec, bounds[b], source_ + ":" + std::to_string(l.number) + ": " + l.key);
    }
    if (axis.lo.size() != axis.hi.size())
      fail(l.number, where + "the two bounds of uniform() have different numbers of components");
    for (std::size_t c = 0; c < axis.lo.size(); ++c)
      if (!(axis.lo[c] <= axis.hi[c])) fail(l.number, where + "uniform(a, b) needs a <= b for every component");
    samples_.push_back(std::move(axis));
  }

  // A list: vectors separate values with ';' (',' separates components);
  // scalars and strings take ',' or ';'.
  std::vector<std::string> splitList(const std::string& value, bool vector, const Line& l) const {
    std::vector<std::string> out;
    std::string normalized = value;
    if (!vector)
      for (char& c : normalized)
        if (c == ';') c = ',';
    for (const std::string& v : splitOn(normalized, vector ? ';' : ',')) {
      if (v.empty()) fail(l.number, l.key + ": empty value in the list '" + value + "'");
      out.push_back(v);
    }
    return out;
  }

  std::vector<std::string> valuesOf(const OptionSpec& spec, const Line& l) const {
    const bool numeric = spec.type == OptionType::Double || spec.type == OptionType::Int;
    const std::string& v = l.value;
    const bool is_linspace = v.rfind("linspace(", 0) == 0;
    const bool is_range = numeric && v.find(':') != std::string::npos;
    if ((is_linspace || is_range) && !numeric)
      fail(l.number, l.key + ": ranges and linspace() apply to double and int options; list vector values with ';'");
    if (is_linspace) return linspace(l);
    if (is_range) return range(l);
    return splitList(v, spec.type == OptionType::DoubleVector, l);
  }

  std::vector<std::string> linspace(const Line& l) const {
    const std::string& v = l.value;
    const std::string usage = "; allowed: linspace(a, b, n), n an integer >= 1";
    if (v.back() != ')') fail(l.number, l.key + ": malformed '" + v + "'" + usage);
    const std::vector<std::string> args = splitOn(v.substr(9, v.size() - 10), ',');
    double a = 0, b = 0, n = 0;
    if (args.size() != 3 || !parseDouble(args[0], a) || !parseDouble(args[1], b) || !parseDouble(args[2], n))
      fail(l.number, l.key + ": malformed '" + v + "'" + usage);
    if (n < 1 || n != std::trunc(n) || n > static_cast<double>(kMaxCases))
      fail(l.number, l.key + ": linspace n = " + args[2] + usage);
    const auto count = static_cast<std::size_t>(n);
    const double scale = std::max(std::fabs(a), std::fabs(b));
    std::vector<std::string> out;
    for (std::size_t k = 0; k < count; ++k) {
      // The end points exactly as written; interior points from a + (b − a) k / (n − 1).
      const double x = k == 0 ? a : k + 1 == count ? b : a + (b - a) * static_cast<double>(k) / static_cast<double>(count - 1);
      out.push_back(k == 0 ? args[0] : k + 1 == count ? args[1] : rangeText(x, scale));
    }
    return out;
  }

  std::vector<std::string> range(const Line& l) const {
    const std::string& v = l.value;
    const std::string usage = "; allowed: start:step:stop with step != 0 towards stop";
    const std::vector<std::string> parts = splitOn(v, ':');
    double a = 0, step = 0, b = 0;
    if (parts.size() != 3 || !parseDouble(parts[0], a) || !parseDouble(parts[1], step) || !parseDouble(parts[2], b))
      fail(l.number, l.key + ": malformed range '" + v + "'" + usage);
    if (step == 0.0) fail(l.number, l.key + ": range '" + v + "' has a zero step" + usage);
    // Stop inclusive within half a step: 0:0.1:0.3 has 4 values despite rounding.
    const double steps = std::floor((b - a) / step + 0.5);
    if (steps < 0) fail(l.number, l.key + ": range '" + v + "' is empty (step points away from stop)" + usage);
    if (steps + 1 > static_cast<double>(kMaxCases)) fail(l.number, l.key + ": range '" + v + "' has too many values");
    const double scale = std::max({std::fabs(a), std::fabs(b), std::fabs(step)});
    std::vector<std::string> out;
    for (std::size_t k = 0; k <= static_cast<std::size_t>(steps); ++k)
      out.push_back(k == 0 ? parts[0] : rangeText(a + static_cast<double>(k) * step, scale));
    return out;
  }

  Grid expand() {
    Grid grid;
    grid.source = source_;
    grid.text = text_;
    std::vector<const Axis*> varied;
    for (const Axis& a : axes_) {
      if (a.values.size() > 1) {
        varied.push_back(&a);
        grid.varied_options.push_back(a.option);
      }
    }
    for (const SampleAxis& s : samples_) grid.varied_options.push_back(s.option);
    const std::size_t per_cell = samples_.empty() ? 1 : sample_n_;
    std::size_t cells = 1;
    for (const Axis* a : varied) {
      if (cells > kMaxCases / a->values.size()) fail(a->line, "the grid has more than 10000000 cases");
      cells *= a->values.size();
    }
    if (cells > kMaxCases / per_cell) fail(samples_.front().line, "the grid has more than 10000000 cases");
    const std::size_t total = cells * per_cell;

    std::vector<GridCase> cases;
    cases.reserve(total);
    std::vector<std::size_t> digit(varied.size(), 0);
    for (std::size_t cell = 0; cell < cells; ++cell) {
      // Mixed-radix digits, the last varied option fastest.
      std::size_t rest = cell;
      for (std::size_t k = varied.size(); k-- > 0;) {
        digit[k] = rest % varied[k]->values.size();
        rest /= varied[k]->values.size();
      }
      for (std::size_t j = 0; j < per_cell; ++j) {
        const std::size_t i = cell * per_cell + j;
        GridCase c = makeCase(varied, digit, i);
        if (!validate(c, total)) continue;
        cases.push_back(std::move(c));
      }
    }
    for (std::size_t i = 0; i < cases.size(); ++i) {
      cases[i].index = i;
      cases[i].name = caseName(i, cases.size());
      cases[i].scenario.name = cases[i].name;
    }
    grid.cases = std::move(cases);
    if (grid.cases.empty()) throw OptionError(source_ + ": every case of the grid is invalid (invalid = skip)");
    return grid;
  }

  GridCase makeCase(const std::vector<const Axis*>& varied, const std::vector<std::size_t>& digit,
                    std::size_t i) const {
    GridCase c;
    c.index = i;
    Scenario s;
    // paper_test first, so that the options below can still override it.
    for (const Axis& a : axes_) {
      if (a.option != kPaperTest) continue;
      const std::size_t k = indexOf(varied, &a);
      const std::string& v = k < varied.size() ? a.values[digit[k]] : a.values.front();
      s = paperTests(s)[static_cast<std::size_t>(std::stoi(v) - 1)];
      c.extra_parameters.emplace_back(kPaperTest, std::stod(v));
    }
    for (const Axis& a : axes_) {
      const std::size_t k = indexOf(varied, &a);
      const std::string& v = k < varied.size() ? a.values[digit[k]] : a.values.front();
      if (k < varied.size()) c.varied.emplace_back(a.option, v);
      if (a.option != kPaperTest) setOption(s, a.option, v);
    }
    if (!samples_.empty()) {
      std::seed_seq seq{static_cast<std::uint32_t>(seed_), static_cast<std::uint32_t>(i)};
      std::mt19937_64 gen(seq);
      for (const SampleAxis& a : samples_) {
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
    c.scenario = s;
    return c;
  }

  static std::size_t indexOf(const std::vector<const Axis*>& varied, const Axis* a) {
    for (std::size_t k = 0; k < varied.size(); ++k)
      if (varied[k] == a) return k;
    return varied.size();
  }

  // Every case is checked before anything runs: a grid fails at once, not
  // after hours, and names the case and its values.
  bool validate(GridCase& c, std::size_t total) const {
    try {
      validateScenario(c.scenario);
      return true;
    } catch (const OptionError& e) {
      if (skip_invalid_) return false;
      std::string values;
      for (const auto& [k, v] : c.varied) values += (values.empty() ? "" : ", ") + k + " = " + v;
      // Named as it would be without skipping: the case count is the full product.
      throw OptionError(source_ + ": " + caseName(c.index, total) + (values.empty() ? "" : " (" + values + ")") +
                        ": " + e.what() + " (or set invalid = skip under [grid] to drop such cases)");
    }
  }

  std::string text_, source_;
  std::vector<Axis> axes_;
  std::vector<SampleAxis> samples_;
  std::uint64_t sample_n_ = 1;
  std::uint64_t seed_ = 0;
  bool skip_invalid_ = false;
};

}  // namespace

std::string caseName(std::size_t index, std::size_t count) {
  const int width = std::max<int>(4, static_cast<int>(std::to_string(count).size()));
  std::string digits = std::to_string(index);
  return "case-" + std::string(static_cast<std::size_t>(std::max<int>(0, width - static_cast<int>(digits.size()))), '0') +
         digits;
}

Grid parseGridText(const std::string& text, const std::string& source) { return Parser(text, source).parse(); }

Grid loadGridFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw OptionError("--grid: cannot read '" + path + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  return parseGridText(buf.str(), path);
}

std::vector<std::string> builtinStudies() { return {"thresholds", "rotor", "detection", "integrators"}; }

std::string builtinStudyText(const std::string& name) {
  if (name == "thresholds")
    return "# lwr-batch --study thresholds: relax/abort thresholds around the paper's 3 and 4 N*m\n"
           "# (sec. VI) and the null-space reflex gain K_R0 around its 50, on the default scene;\n"
           "# r_abort from 0 (never abort: relax only) to above the residual's peak (7.7-12 N*m),\n"
           "# so that the grid holds both sides of the trade-off: abandon the task or keep it.\n"
           "# Only pairs with r_abort > r_relax (> max r_low = 2 N*m) or r_abort = 0.\n"
           "strategy = relax\n"
           "[grid]\n"
           "invalid = skip\n"
           "[strategy]\n"
           "K_R0 = 25; 50; 100\n"  // a vector option: values split by ;
           "[monitor]\n"
           "r_relax = 2.5:0.5:4.5\n"
           "r_abort = 0, 4, 6, 8, 10, 12\n";
  if (name == "rotor")
    return "# lwr-batch --study rotor: the paper's three tests with scaled reflected rotor inertias\n"
           "# (each scale's tests 1, 2, 3 are consecutive cases, for test-2/test-1 comparisons).\n"
           "model.rotor_inertia_scale = 0.5, 1, 2, 5\n"
           "paper_test = 1, 2, 3\n";
  if (name == "detection")
    return "# lwr-batch --study detection: the detector alone (strategy none, the paper's test 1 path\n"
           "# and sphere) with Gaussian noise on the torque the observer is told was applied, against\n"
           "# the detection-threshold scale (r_low_scale * r_low, r_low = 1 % of the torque limits).\n"
           "# From noise-free cases (no false alarms) to thresholds below the noise floor (false\n"
           "# alarms); metrics: false_alarm_count, contact_detection_delay_s, free-motion residual RMS.\n"
           "strategy = none\n"
           "[monitor]\n"
           "r_low_scale = 0.1, 0.2, 0.3, 0.5, 0.75, 1, 1.5, 2, 3\n"
           "[sensors]\n"
           "tau_noise = 0, 0.25, 0.5, 1, 2\n";
  if (name == "integrators")
    return "# lwr-batch --study integrators: the paper's test 1 for contact stiffness 1e4..1e7 N/m with\n"
           "# every integrator over its accuracy (tolerance) range. Per stiffness, the rk-merson run at\n"
           "# accuracy 1e-10 is the reference peak force; lwr-report draws the peak-force error against\n"
           "# wall time (/timing) and names the fastest integrator to 1 %. Run it with --jobs 1 for\n"
           "# wall times that other processes do not disturb.\n"
           "paper_test = 1\n"
           "integrator = rk-merson, rk3, verlet, cpodes, cvode, cvode-adams\n"
           "[obstacle]\n"
           "stiffness = 1e4, 1e5, 1e6, 1e7\n"
           "[integrator]\n"
           "accuracy = 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-10\n";
  std::string allowed;
  for (const std::string& s : builtinStudies()) allowed += (allowed.empty() ? "" : ", ") + s;
  throw OptionError("--study: '" + name + "' is not a built-in study; allowed: " + allowed);
}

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

}  // namespace lwr
