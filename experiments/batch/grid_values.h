#pragma once
// The value side of a grid file line (docs/batch.md): lists, start:step:stop
// ranges, linspace(a, b, n) and uniform(a, b) bounds, expanded into the text
// of each value, and the decimal text of generated numbers. Numbers are read
// with parseNumber (experiments/scenario/ini.h): decimal only, whatever the
// locale. Errors throw OptionError "WHERE: KEY: ..." (WHERE = "file:line").
#include <functional>
#include <string>
#include <vector>

namespace lwr::grid {

// One `key = value` line of a grid file.
struct ValueLine {
  std::string where;  // "file:line"
  std::string key;    // full option name
  std::string value;  // trimmed, non-empty
};

// A finite decimal number (text trimmed first); false otherwise.
bool parseFinite(const std::string& text, double& v);

// Shortest %.{p}g text that reads back as exactly v: what the user would
// have typed, and lossless (p = 17 always round-trips).
std::string exactText(double v);

// A list: vectors separate values with ';' (',' separates components);
// scalars and strings take ',' or ';'. No element may be empty.
std::vector<std::string> listValues(const ValueLine& l, bool vector);

// The values of a range or linspace(), generated on demand (a grid of 10^7
// values along one axis keeps three numbers, not 10^7 texts).
struct Sequence {
  bool linspace = false;
  double a = 0.0, step = 0.0, b = 0.0;  // range: a + k step; linspace: a + (b − a) k / (n − 1)
  double scale = 1.0;                   // of the shortest-decimal rounding
  std::size_t n = 0;
  std::string first, last;  // as written: range start, linspace end points
  std::size_t size() const { return n; }
  std::string at(std::size_t k) const;
};

// linspace(a, b, n): n >= 1 values, the end points exactly as written.
Sequence linspaceValues(const ValueLine& l, std::size_t max_values);

// start:step:stop, stop inclusive within half a step.
Sequence rangeValues(const ValueLine& l, std::size_t max_values);

// uniform(a, b), or uniform(a1,a2,...; b1,b2,...) for vectors: the bounds
// per component (lo <= hi). `check_bound` is called with the text of each
// bound once its numbers are read (both bounds must be allowed values of the
// option: the range is convex).
struct UniformBounds {
  std::vector<double> lo, hi;
};
UniformBounds uniformBounds(const ValueLine& l, bool vector,
                            const std::function<void(const std::string&)>& check_bound);

}  // namespace lwr::grid
