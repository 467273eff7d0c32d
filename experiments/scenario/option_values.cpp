// Option values: the generated table (docs/options.md via options_table.inc)
// and the one parser of option text, shared by the command line, the INI
// files and grid runners, with one set of error messages.
#include "experiments/scenario/option_values.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "experiments/scenario/ini.h"

namespace lwr {

std::string quoted(const std::string& s) { return '"' + s + '"'; }

std::string formatNumber(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

#include "experiments/scenario/options_table.inc"

const char* const kBoolWords[][2] = {{"true", "1"}, {"false", "0"}, {"1", "1"}, {"0", "0"},
                                     {"yes", "1"},  {"no", "0"},    {"on", "1"}, {"off", "0"}};

bool parseBool(const std::string& text, bool& v) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const auto& word : kBoolWords)
    if (lower == word[0]) {
      v = word[1][0] == '1';
      return true;
    }
  return false;
}

}  // namespace

// "allowed: > 0 (N/m^n)", with the value count for vectors.
std::string allowedText(const OptionSpec& spec) {
  if (spec.type == OptionType::Bool) return "allowed: true, false, 1, 0, yes, no, on, off";
  std::string text = std::string("allowed: ") + spec.range_text;
  if (std::string(spec.unit) != "-") text += std::string(" (") + spec.unit + ")";
  if (spec.type == OptionType::Int) text += ", integer";
  if (spec.type == OptionType::DoubleVector)
    text += ", " + std::string(spec.broadcast ? "1 or " : "") + std::to_string(spec.count) +
            " comma-separated values";
  return text;
}

namespace {

[[noreturn]] void fail(const OptionSpec& spec, const std::string& where, const std::string& detail) {
  throw OptionError(where + ": " + detail + "; " + allowedText(spec));
}

// ---------------------------------------------------------------------------
// Checks shared by parsing (text as typed) and validateScenario (stored values).

bool inRange(const OptionSpec& spec, double v) {
  bool above = spec.min_inclusive ? v >= spec.min : v > spec.min;
  bool below = spec.max_inclusive ? v <= spec.max : v < spec.max;
  return above && below;
}

// `shown` is the value as the user wrote it; `element` is 1-based, 0 for scalars.
void checkNumber(const OptionSpec& spec, double v, const std::string& shown, const std::string& where,
                 int element) {
  const std::string what = element ? "value " + std::to_string(element) + " (" + shown + ")" : shown;
  if (!std::isfinite(v)) fail(spec, where, what + " is not a finite number");
  if (!inRange(spec, v)) fail(spec, where, what + " is out of range");
  if (spec.type == OptionType::Int && v != std::trunc(v)) fail(spec, where, what + " is not an integer");
  // Held in an int field: an unbounded range (e.g. sensors.seed >= 0) still stops at INT_MAX.
  if (spec.type == OptionType::Int && std::abs(v) > std::numeric_limits<int>::max())
    fail(spec, where, what + " does not fit an int (|value| <= " + std::to_string(std::numeric_limits<int>::max()) + ")");
}

void checkString(const OptionSpec& spec, const std::string& v, const std::string& where) {
  if (spec.nonzero && v.empty()) fail(spec, where, "the value is empty");
  if (!*spec.choices) return;
  for (const std::string& choice : split(spec.choices, '|'))
    if (v == choice) return;
  fail(spec, where, quoted(v) + " is not allowed");
}

void checkNonzero(const OptionSpec& spec, const std::vector<double>& v, const std::string& shown,
                  const std::string& where) {
  if (spec.nonzero && std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; }))
    fail(spec, where, shown + " is zero");
}

// Integers are held in a double (exact up to 2^53) and range-checked to fit an int.
double parseScalar(const OptionSpec& spec, const std::string& text, const std::string& where, int element) {
  double v = 0.0;
  const NumberSyntax syntax = parseNumber(text, v);
  if (syntax != NumberSyntax::Ok) {
    const std::string what = element ? "value " + std::to_string(element) + " (" + quoted(text) + ")" : quoted(text);
    const bool huge = syntax == NumberSyntax::BeyondDouble;
    fail(spec, where, what + (huge ? " is beyond the range of a double" : " is not a number"));
  }
  checkNumber(spec, v, text, where, element);
  return v;
}

std::vector<double> parseVector(const OptionSpec& spec, const std::string& text, const std::string& where) {
  std::vector<std::string> parts = split(text, ',');
  const int n = static_cast<int>(parts.size());
  if (n != spec.count && !(spec.broadcast && n == 1))
    fail(spec, where, "got " + std::to_string(n) + (n == 1 ? " value (" : " values (") + quoted(text) + ")");
  std::vector<double> values;
  for (int i = 0; i < n; ++i) values.push_back(parseScalar(spec, trim(parts[i]), where, n == 1 ? 0 : i + 1));
  values.resize(spec.count, values.front());  // broadcast a single value
  checkNonzero(spec, values, text, where);
  return values;
}

}  // namespace

namespace {
// A stored number that passes checkNumber (no message text built: grids check every case).
bool numberOk(const OptionSpec& spec, double v) {
  return std::isfinite(v) && inRange(spec, v) &&
         (spec.type != OptionType::Int ||
          (v == std::trunc(v) && std::abs(v) <= std::numeric_limits<int>::max()));
}
}  // namespace

void checkStored(const OptionSpec& spec, const AttributeValue& value) {
  if (spec.type == OptionType::Double || spec.type == OptionType::Int) {
    if (numberOk(spec, std::get<double>(value))) return;
  } else if (spec.type == OptionType::DoubleVector) {
    const auto& v = std::get<std::vector<double>>(value);
    if (std::all_of(v.begin(), v.end(), [&](double x) { return numberOk(spec, x); }) &&
        !(spec.nonzero && std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; })))
      return;
  }
  const std::string where = spec.name;
  if (spec.type == OptionType::String) return checkString(spec, std::get<std::string>(value), where);
  if (spec.type == OptionType::Bool) return;
  if (spec.type != OptionType::DoubleVector) {
    double v = std::get<double>(value);
    return checkNumber(spec, v, formatNumber(v), where, 0);
  }
  const auto& v = std::get<std::vector<double>>(value);
  std::string shown;
  for (std::size_t i = 0; i < v.size(); ++i) {
    checkNumber(spec, v[i], formatNumber(v[i]), where, static_cast<int>(i) + 1);
    shown += (i ? "," : "") + formatNumber(v[i]);
  }
  checkNonzero(spec, v, shown, where);
}

const std::vector<OptionSpec>& optionTable() {
  static const std::vector<OptionSpec> table(std::begin(kGeneratedOptionTable), std::end(kGeneratedOptionTable));
  return table;
}

const OptionSpec* findOption(const std::string& name) {
  for (const OptionSpec& spec : optionTable())
    if (name == spec.name) return &spec;
  return nullptr;
}

AttributeValue parseOptionValue(const OptionSpec& spec, const std::string& text, const std::string& where) {
  const std::string t = trim(text);
  switch (spec.type) {
    case OptionType::Double:
    case OptionType::Int: return parseScalar(spec, t, where, 0);
    case OptionType::Bool: {
      bool b = false;
      if (!parseBool(t, b)) fail(spec, where, quoted(t) + " is not a bool");
      return b ? 1.0 : 0.0;
    }
    case OptionType::String: checkString(spec, t, where); return t;
    case OptionType::DoubleVector: return parseVector(spec, t, where);
  }
  throw std::logic_error("parseOptionValue: unknown option type");
}

}  // namespace lwr
