// run_batch's grids (python/py_batch.h): a dict written as a grid file's text,
// a list of scenarios as listed cases.
#include <algorithm>
#include <charconv>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "experiments/scenario/options.h"
#include "experiments/scenario/scenario_ini.h"
#include "experiments/sim/runner.h"
#include "python/py_batch.h"

namespace py = pybind11;

namespace lwr::pyapi {
namespace {

bool isSequence(const py::handle& v) {
  return !py::isinstance<py::str>(v) && !py::isinstance<py::bytes>(v) && !py::isinstance<py::dict>(v) &&
         py::hasattr(v, "__iter__");
}

// One value: bools true/false, ints as they are, floats in Python's shortest exact text (the
// parser reads them back bit for bit), strings as they are.
std::string scalarText(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) {
    const std::string s = v.cast<std::string>();
    if (s.find_first_of("\n\r") != std::string::npos)
      throw py::value_error("grid: " + key + ": a value may not contain a line break");
    return s;
  }
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::hasattr(v, "__float__")) return py::repr(py::float_(v.cast<double>())).cast<std::string>();
  throw py::value_error("grid: " + key + ": " + py::repr(v).cast<std::string>() +
                        " is not a value; allowed: numbers, bools, strings, sequences of them");
}

// A vector value: its components comma-separated.
std::string vectorText(const std::string& key, const py::handle& v) {
  std::string s;
  for (const py::handle c : v) {
    if (isSequence(c)) throw py::value_error("grid: " + key + ": a vector's component is itself a sequence");
    s += (s.empty() ? "" : ",") + scalarText(key, c);
  }
  return s;
}

// The right-hand side of `key = ...` (docs/batch.md): a string as it is (a list, a range,
// linspace()); a sequence as a list of values (';' between vectors, ',' between scalars); a
// sequence of numbers for a vector option is one vector.
std::string valuesText(const std::string& key, const py::handle& v) {
  if (!isSequence(v)) return scalarText(key, v);
  const OptionSpec* spec = findOption(key);
  const bool vector = spec && spec->type == OptionType::DoubleVector;
  bool nested = false;
  for (const py::handle item : v) nested = nested || isSequence(item);
  if (vector && !nested) return vectorText(key, v);
  std::string s;
  for (const py::handle item : v) {
    if (isSequence(item) && !vector)
      throw py::value_error("grid: " + key + ": a list of sequences is for vector options only");
    s += (s.empty() ? "" : vector ? "; " : ", ") + (vector ? vectorText(key, item) : scalarText(key, item));
  }
  return s;
}

// A [sample] entry: n and seed as numbers, an option's (lo, hi) as uniform(lo, hi), a string as it is.
std::string sampleText(const std::string& key, const py::handle& v) {
  if (!isSequence(v) || key == "n" || key == "seed") return scalarText(key, v);
  std::vector<std::string> bounds;
  for (const py::handle b : v) bounds.push_back(isSequence(b) ? vectorText(key, b) : scalarText(key, b));
  if (bounds.size() != 2)
    throw py::value_error("grid: sample: " + key + ": give (low, high) or 'uniform(low, high)'; got " +
                          std::to_string(bounds.size()) + " values");
  const bool vector = bounds[0].find(',') != std::string::npos;
  return "uniform(" + bounds[0] + (vector ? "; " : ", ") + bounds[1] + ")";
}

void flatten(const py::dict& d, const std::string& prefix, std::vector<std::pair<std::string, py::handle>>& out) {
  for (const auto& [k, v] : d) {
    const std::string key = prefix + py::str(k).cast<std::string>();
    if (py::isinstance<py::dict>(v)) flatten(v.cast<py::dict>(), key + ".", out);
    else out.emplace_back(key, v);
  }
}

std::string sectionText(const char* section, const py::handle& entries) {
  if (!py::isinstance<py::dict>(entries))
    throw py::value_error(std::string("grid: '") + section + "' takes a dict of its settings (docs/batch.md)");
  std::vector<std::pair<std::string, py::handle>> kv;
  flatten(entries.cast<py::dict>(), "", kv);
  std::string text = std::string("[") + section + "]\n";
  for (const auto& [k, v] : kv)
    text += k + " = " + (std::string(section) == "sample" ? sampleText(k, v) : scalarText(k, v)) + "\n";
  return text;
}

std::string attributeText(const AttributeValue& v) {
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  const auto number = [](double x) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
  };
  if (const double* d = std::get_if<double>(&v)) return number(*d);
  std::string s;
  for (double x : std::get<std::vector<double>>(v)) s += (s.empty() ? "" : ",") + number(x);
  return s;
}

}  // namespace

std::string gridText(const py::dict& grid) {
  std::string top, sections;
  for (const auto& [k, v] : grid) {
    const std::string key = py::str(k).cast<std::string>();
    if (key == "grid" || key == "sample") {
      sections += sectionText(key.c_str(), v);
      continue;
    }
    std::vector<std::pair<std::string, py::handle>> kv;
    if (py::isinstance<py::dict>(v)) flatten(v.cast<py::dict>(), key + ".", kv);
    else kv.emplace_back(key, v);
    for (const auto& [name, value] : kv) {
      if (name.find_first_of("=[]#\n\r") != std::string::npos)
        throw py::value_error("grid: '" + name + "' is not an option name (docs/options.md)");
      top += name + " = " + valuesText(name, value) + "\n";
    }
  }
  return top + sections;
}

Grid scenarioGrid(const py::sequence& scenarios) {
  std::vector<Scenario> list;
  for (const py::handle s : scenarios) list.push_back(s.cast<Scenario>());
  if (list.empty()) throw py::value_error("run_batch: the list of scenarios is empty");
  std::set<std::string> names;
  for (const Scenario& s : list) names.insert(s.name);
  const bool own_names = names.size() == list.size();
  // The options whose values differ between the scenarios (or that some lack), in first-seen order.
  std::vector<std::vector<std::pair<std::string, AttributeValue>>> attributes;
  std::vector<std::map<std::string, AttributeValue>> by_name;
  std::vector<std::string> order;
  for (const Scenario& s : list) {
    attributes.push_back(scenarioAttributes(s));
    by_name.emplace_back(attributes.back().begin(), attributes.back().end());
    for (const auto& [option, value] : attributes.back())
      if (std::find(order.begin(), order.end(), option) == order.end()) order.push_back(option);
  }
  std::vector<std::string> varied;
  for (const std::string& option : order) {
    if (option == "name") continue;
    const auto first = by_name[0].find(option);
    for (const auto& a : by_name) {
      const auto it = a.find(option);
      if (it == a.end() || first == by_name[0].end() || it->second != first->second) {
        varied.push_back(option);
        break;
      }
    }
  }
  std::string text = "# lwrcollision.run_batch: " + std::to_string(list.size()) +
                     " scenarios given as a list, not a grid file; each case's Scenario.to_ini():\n";
  std::vector<GridCase> cases;
  for (std::size_t i = 0; i < list.size(); ++i) {
    GridCase c;
    c.index = i;
    c.name = own_names ? list[i].name : caseName(i, list.size());
    c.scenario = list[i];
    c.scenario.name = c.name;
    for (const auto& [option, value] : attributes[i])
      if (std::find(varied.begin(), varied.end(), option) != varied.end()) c.varied.emplace_back(option, attributeText(value));
    text += "#\n# " + c.name + "\n";
    std::string ini = scenarioIniText(c.scenario);
    for (std::size_t start = 0; start < ini.size();) {
      const std::size_t end = std::min(ini.find('\n', start), ini.size());
      text += "#   " + ini.substr(start, end - start) + "\n";
      start = end + 1;
    }
    cases.push_back(std::move(c));
  }
  return Grid::fromCases("run_batch scenarios", text, varied, std::move(cases));
}

}  // namespace lwr::pyapi
