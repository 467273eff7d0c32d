// lwrcollision.Scenario: a scenario of docs/options.md built as the command line
// builds it, so that validation gives the command line's messages (ValueError).
// Keyword overrides go through the command-line parser itself ("--name=value"),
// then applyOptions and validateScenario, exactly as lwr-sim applies its
// options to a --scenario file.
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "experiments/scenario/options.h"
#include "experiments/scenario/robot_defaults.h"
#include "experiments/scenario/scenario_ini.h"
#include "experiments/sim/runner.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lwr::pyapi {
namespace {

// A number as the parser reads it back exactly (17 significant digits).
std::string numberText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// One Python value as option text: bool true/false, numbers exact, sequences
// comma-separated (vectors), strings as they are.
std::string optionText(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::int_>(v)) return std::to_string(v.cast<long long>());
  if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
    if (!py::hasattr(v, "__len__")) return numberText(v.cast<double>());
  }
  if (py::hasattr(v, "__iter__")) {
    std::string s;
    for (const py::handle item : v) s += (s.empty() ? "" : ",") + optionText(item);
    return s;
  }
  return py::str(v).cast<std::string>();
}

// {"obstacle": {"stiffness": 2e4}, "name": "x"} -> ("obstacle.stiffness", "20000"), ("name", "x").
void flatten(const py::dict& d, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  for (const auto& [k, v] : d) {
    const std::string key = prefix + py::str(k).cast<std::string>();
    if (py::isinstance<py::dict>(v))
      flatten(v.cast<py::dict>(), key + ".", out);
    else
      out.emplace_back(key, optionText(v));
  }
}

}  // namespace

// The overrides as a command line, parsed and applied to `s` (validated).
void applyOverrides(Scenario& s, const py::dict& overrides) {
  std::vector<std::pair<std::string, std::string>> kv;
  flatten(overrides, "", kv);
  if (kv.empty()) {
    validateScenario(s);
    return;
  }
  std::vector<std::string> args{"lwrcollision"};
  for (const auto& [k, v] : kv) {
    if (findOption(k)) {
      args.push_back("--" + k + "=" + v);  // one token: a value may start with '-'
    } else {
      args.push_back("--" + k);  // unknown: the parser's message names it as the command line does
      args.push_back(v);
    }
  }
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  const auto desc = scenarioOptions();
  const auto vm = parseCommandLine(static_cast<int>(argv.size()), argv.data(), desc);
  applyOptions(vm, s);
}

// The robot the options name (model.robot, or model={"robot": ...}), "" for none:
// its defaults lie under every option (experiments/scenario/robot_defaults.h).
static std::string robotOf(const py::dict& overrides) {
  std::vector<std::pair<std::string, std::string>> kv;
  flatten(overrides, "", kv);
  std::string robot;
  for (const auto& [k, v] : kv)
    if (k == "model.robot") robot = v;
  return robot;
}

namespace {

py::object attributeObject(const AttributeValue& v) {
  if (const double* d = std::get_if<double>(&v)) return py::float_(*d);
  if (const std::string* s = std::get_if<std::string>(&v)) return py::str(*s);
  const auto& vec = std::get<std::vector<double>>(v);
  return py::array_t<double>(static_cast<py::ssize_t>(vec.size()), vec.data());
}

py::dict optionsDict(const Scenario& s) {
  py::dict d;
  for (const auto& [name, value] : scenarioAttributes(s)) d[py::str(name)] = attributeObject(value);
  return d;
}

Scenario fromIni(const std::string& path, const py::kwargs& overrides) {
  requireRegularFile("--scenario", path);
  Scenario s = loadScenarioFile(path, robotOf(overrides));
  applyOverrides(s, overrides);
  return s;
}

// The paper's tests 1-3 (runs test1..test3) with the overrides applied to each, as lwr-sim does
// without --test: the thresholds that distinguish them are refused.
std::vector<Scenario> paperTestScenarios(const py::kwargs& overrides) {
  std::vector<std::pair<std::string, std::string>> kv;
  flatten(overrides, "", kv);
  for (const auto& [k, v] : kv) {
    if (k == "monitor.r_relax" || k == "monitor.r_abort")
      throw OptionError("--" + k +
                        " would erase the difference between the paper's three tests; "
                        "use it with --test N, --strategy NAME or --scenario FILE");
    if (k == "name")
      throw OptionError("--name: the paper's runs are named test1, test2, test3; allowed with --scenario FILE "
                        "or --strategy NAME");
  }
  std::vector<Scenario> tests = paperTests(robotScenario(robotOf(overrides)));
  for (Scenario& s : tests) applyOverrides(s, overrides);
  return tests;
}

}  // namespace

void bindScenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario",
                             "One simulated case: every option of docs/options.md, SI units.\n\n"
                             "Scenario(**options) starts from the defaults (the paper's scene); option names are "
                             "those of docs/options.md, dotted ones passed as **{\"obstacle.stiffness\": 2e4} or "
                             "nested, obstacle={\"stiffness\": 2e4}. Values: numbers, bools, strings, sequences "
                             "for vectors. A bad value raises ValueError with the command line's message.")
      .def(py::init([](const py::kwargs& kw) {
             Scenario s = robotScenario(robotOf(kw));
             applyOverrides(s, kw);
             return s;
           }),
           "The defaults with the given options (validated as lwr-sim validates them).")
      .def_static("from_ini", &fromIni, py::arg("path"),
                  "The scenario of an INI file (as lwr-sim --scenario FILE), then the given options on top "
                  "(as lwr-sim's command line).")
      .def("replace",
           [](const Scenario& s, const py::kwargs& kw) {
             Scenario c = s;
             applyOverrides(c, kw);
             return c;
           },
           "A copy with the given options changed (validated).")
      .def_property_readonly("name", [](const Scenario& s) { return s.name; }, "The run's name (/runs/<name>).")
      .def("options", &optionsDict, "Every option and its value, in the table's order (the HDF5 run attributes).")
      .def("__getitem__",
           [](const Scenario& s, const std::string& option) {
             for (const auto& [name, value] : scenarioAttributes(s))
               if (name == option) return attributeObject(value);
             throw py::key_error("'" + option + "' is not an option of docs/options.md");
           },
           py::arg("option"), "The value of one option, e.g. s['obstacle.stiffness'].")
      .def("to_ini", [](const Scenario& s) { return scenarioIniText(s); },
           "The INI text that Scenario.from_ini (and lwr-sim --scenario) reads back to this scenario.")
      .def("__repr__", [](const Scenario& s) { return "<lwrcollision.Scenario '" + s.name + "'>"; });
  m.def("paper_tests", &paperTestScenarios,
        "The paper's three tests (runs test1, test2, test3; docs/design.md sec. 7) with the given options "
        "applied to each, as lwr-sim without --test applies them (monitor.r_relax, monitor.r_abort and name "
        "are refused).");
}

Vec7 toVec7(const py::handle& values, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!a || a.size() != kNumJoints)
    throw py::value_error(what + ": expected 7 values (joints 1..7), got " +
                                (a ? std::to_string(a.size()) : std::string("no array")));
  Vec7 v;
  for (int j = 0; j < kNumJoints; ++j) {
    v[j] = a.data()[j];
    if (!std::isfinite(v[j]))
      throw py::value_error(what + ": joint " + std::to_string(j + 1) + " is not finite");
  }
  return v;
}

}  // namespace lwr::pyapi
