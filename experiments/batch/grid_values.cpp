#include "experiments/batch/grid_values.h"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>

#include "experiments/scenario/ini.h"
#include "experiments/scenario/option_error.h"

namespace lwr::grid {
namespace {

[[noreturn]] void fail(const ValueLine& l, const std::string& message) {
  throw OptionError(l.where + ": " + l.key + ": " + message);
}

// The pieces between the separators, each trimmed.
std::vector<std::string> splitOn(const std::string& s, char sep) {
  std::vector<std::string> out = split(s, sep);
  for (std::string& piece : out)
    if (!piece.empty() && (std::isspace(static_cast<unsigned char>(piece.front())) ||
                           std::isspace(static_cast<unsigned char>(piece.back()))))
      piece = trim(piece);
  return out;
}

// A value as quoted in a message: one line of a grid may hold megabytes.
std::string shown(const std::string& v) {
  return v.size() <= 80 ? v : v.substr(0, 60) + "... (" + std::to_string(v.size()) + " characters)";
}

// %.{p}g in the "C" locale whatever the global one (to_chars is specified so).
std::string generalText(double v, int precision) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
  return std::string(buf, r.ptr);
}

double readBack(const std::string& text) {
  double x = 0.0;
  parseNumber(text, x);
  return x;
}

// A generated range value: the shortest decimal within 1e-12 (relative to the
// range's scale) of a + k·step, so 0:0.1:0.3 gives 0.3, not 0.30000000000000004.
std::string rangeText(double v, double scale) {
  for (int p = 1; p <= 15; ++p) {
    const std::string text = generalText(v, p);
    if (std::fabs(readBack(text) - v) <= 1e-12 * scale) return text;
  }
  return exactText(v);
}

}  // namespace

bool parseFinite(const std::string& text, double& v) {
  const std::string t = trim(text);
  return !t.empty() && parseNumber(t, v) == NumberSyntax::Ok && std::isfinite(v);
}

std::string exactText(double v) {
  std::string text;
  for (int p = 1; p <= 17; ++p) {
    text = generalText(v, p);
    if (readBack(text) == v) break;
  }
  return text;
}

std::vector<std::string> listValues(const ValueLine& l, bool vector) {
  std::string normalized = l.value;
  if (!vector) std::replace(normalized.begin(), normalized.end(), ';', ',');
  std::vector<std::string> out = splitOn(normalized, vector ? ';' : ',');
  for (std::size_t k = 0; k < out.size(); ++k)
    if (out[k].empty())
      fail(l, "empty value (value " + std::to_string(k + 1) + ") in the list '" + shown(l.value) + "'");
  return out;
}

std::string Sequence::at(std::size_t k) const {
  if (k == 0) return first;
  if (linspace) {
    if (k + 1 == n) return last;
    // Interior points from a + (b − a) k / (n − 1).
    return rangeText(a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1), scale);
  }
  return rangeText(a + static_cast<double>(k) * step, scale);
}

Sequence linspaceValues(const ValueLine& l, std::size_t max_values) {
  const std::string& v = l.value;
  const std::string usage = "; allowed: linspace(a, b, n), n an integer >= 1";
  if (v.back() != ')') fail(l, "malformed '" + shown(v) + "'" + usage);
  const std::vector<std::string> args = splitOn(v.substr(9, v.size() - 10), ',');
  double a = 0, b = 0, n = 0;
  if (args.size() != 3 || !parseFinite(args[0], a) || !parseFinite(args[1], b) || !parseFinite(args[2], n))
    fail(l, "malformed '" + shown(v) + "'" + usage);
  if (n < 1 || n != std::trunc(n)) fail(l, "linspace n = " + args[2] + usage);
  if (n > static_cast<double>(max_values))
    fail(l, "linspace n = " + args[2] + " is above the cap of " + std::to_string(max_values) + " values");
  Sequence s;
  s.linspace = true;
  s.a = a;
  s.b = b;
  s.n = static_cast<std::size_t>(n);
  s.scale = std::max(std::fabs(a), std::fabs(b));
  s.first = args[0];
  s.last = args[1];
  return s;
}

Sequence rangeValues(const ValueLine& l, std::size_t max_values) {
  const std::string& v = l.value;
  const std::string usage = "; allowed: start:step:stop with step != 0 towards stop";
  const std::vector<std::string> parts = splitOn(v, ':');
  double a = 0, step = 0, b = 0;
  if (parts.size() != 3 || !parseFinite(parts[0], a) || !parseFinite(parts[1], step) || !parseFinite(parts[2], b))
    fail(l, "malformed range '" + shown(v) + "'" + usage);
  if (step == 0.0) fail(l, "range '" + shown(v) + "' has a zero step" + usage);
  // Stop inclusive within half a step: 0:0.1:0.3 has 4 values despite rounding.
  const double steps = std::floor((b - a) / step + 0.5);
  if (steps < 0) fail(l, "range '" + shown(v) + "' is empty (step points away from stop)" + usage);
  if (!(steps + 1 <= static_cast<double>(max_values)))
    fail(l, "range '" + shown(v) + "' has more than " + std::to_string(max_values) + " values (the cap)");
  Sequence s;
  s.a = a;
  s.step = step;
  s.b = b;
  s.n = static_cast<std::size_t>(steps) + 1;
  s.scale = std::max({std::fabs(a), std::fabs(b), std::fabs(step)});
  s.first = parts[0];
  return s;
}

UniformBounds uniformBounds(const ValueLine& l, bool vector,
                            const std::function<void(const std::string&)>& check_bound) {
  const std::string& v = l.value;
  if (v.rfind("uniform(", 0) != 0 || v.back() != ')')
    fail(l, "expected uniform(a, b) (vectors: uniform(a1,a2,...; b1,b2,...)), got '" + shown(v) + "'");
  const std::string inner = v.substr(8, v.size() - 9);
  const std::vector<std::string> bounds = splitOn(inner, vector ? ';' : ',');
  if (bounds.size() != 2) fail(l, "uniform() takes two bounds, got '" + shown(inner) + "'");
  UniformBounds out;
  for (int b = 0; b < 2; ++b) {
    std::vector<double>& values = b == 0 ? out.lo : out.hi;
    for (const std::string& c : vector ? splitOn(bounds[b], ',') : std::vector<std::string>{bounds[b]}) {
      double x = 0.0;
      if (!parseFinite(c, x)) fail(l, "'" + c + "' is not a finite number");
      values.push_back(x);
    }
    check_bound(bounds[b]);
  }
  if (out.lo.size() != out.hi.size()) fail(l, "the two bounds of uniform() have different numbers of components");
  for (std::size_t c = 0; c < out.lo.size(); ++c)
    if (!(out.lo[c] <= out.hi[c])) fail(l, "uniform(a, b) needs a <= b for every component");
  return out;
}

}  // namespace lwr::grid
