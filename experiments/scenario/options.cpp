// Scenario options from the command line, INI files and grid runners, and
// back out as HDF5 run attributes. The names, types, defaults and ranges are
// the rows of docs/options.md (option_values.cpp); the fields are reached
// through the generated visitors (option_fields.cpp). Values are registered
// as plain strings and parsed by parseOptionValue, so every source shares
// one parser and one set of error messages.
#include "experiments/scenario/options.h"

#include <filesystem>
#include <map>

#include <boost/program_options/cmdline.hpp>
#include <boost/program_options/parsers.hpp>

#include "experiments/scenario/ini.h"
#include "experiments/scenario/option_fields.h"
#include "experiments/scenario/option_values.h"
#include "experiments/scenario/robot_defaults.h"
#include "model/lwr_parameters.h"
#include "model/urdf_robot.h"

namespace po = boost::program_options;

namespace lwr {
namespace {

// vm entry "origin of NAME": "FILE:LINE" of the INI line that set option NAME
// (storeConfigFile), so that applyOptions names it instead of `--NAME`.
// Never an option name: those have no spaces.
const std::string kOriginPrefix = "origin of ";

// Where a value of `name` in vm came from, as messages name it.
std::string whereOf(const po::variables_map& vm, const std::string& name) {
  const auto it = vm.find(kOriginPrefix + name);
  if (it == vm.end()) return "--" + name;
  return boost::any_cast<std::string>(it->second.value()) + ": " + name;
}

// The model files named by options in vm load as the runner will load them
// (experiments/sim/runner.cpp): the plant's with the physical checks, the
// controller's with its dynamics set. Before anything runs, naming the
// option's origin.
void checkModelFiles(const po::variables_map& vm, const Scenario& s) {
  auto check = [&](const char* option, const std::string& file, const LoadOptions& load) {
    if (!vm.count(option) || file.empty()) return;
    try {
      loadLwrParameters(file, load);
    } catch (const ParameterError& e) {
      throw OptionError(whereOf(vm, option) + ": " + e.what());
    }
  };
  check("model.file", s.model.file, LoadOptions{});
  if (vm.count("model.robot") && !s.model.robot.empty()) {
    try {
      loadRobot(s.model.robot);
    } catch (const ParameterError& e) {
      throw OptionError(whereOf(vm, "model.robot") + ": " + e.what());
    }
  }
  LoadOptions controller;
  controller.dynamics_set = s.model.controller_dynamics;
  controller.allow_physically_inconsistent = true;
  check("model.controller_file", s.model.controller_file, controller);
}

// Unknown keys, repeated keys and bad values of table options, with file:line.
void checkIniEntries(const std::string& path, const std::vector<IniEntry>& entries,
                     const po::options_description& desc) {
  std::map<std::string, int> first_line;
  for (const IniEntry& e : entries) {
    const std::string where = path + ":" + std::to_string(e.line);
    if (!desc.find_nothrow(e.key, false)) throw OptionError(where + ": unknown option '" + e.key + "'");
    auto [it, fresh] = first_line.emplace(e.key, e.line);
    if (!fresh)
      throw OptionError(where + ": " + e.key + " is given twice (first on line " + std::to_string(it->second) + ")");
    if (const OptionSpec* spec = findOption(e.key)) parseOptionValue(*spec, e.value, where + ": " + e.key);
  }
}

}  // namespace

namespace {

// `--robot X` (or --robot=X) is the short form of --model.robot X
// (docs/options.md) where desc has the table options and no `robot` of its own.
std::vector<std::string> withShortForms(int argc, const char* const argv[], const po::options_description& desc) {
  std::vector<std::string> args;
  const bool rewrite = desc.find_nothrow("model.robot", false) && !desc.find_nothrow("robot", false);
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (rewrite && (a == "--robot" || a.rfind("--robot=", 0) == 0)) a = "--model." + a.substr(2);
    args.push_back(std::move(a));
  }
  return args;
}

}  // namespace

po::variables_map parseCommandLine(int argc, const char* const argv[], const po::options_description& desc) {
  // No abbreviations: a prefix that is unique today may not be once options are added.
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  po::variables_map vm;
  try {
    const po::parsed_options parsed =
        po::command_line_parser(withShortForms(argc, argv, desc)).options(desc).style(style).run();
    // Without a positional description Boost keeps a stray word with no
    // option name, and po::store drops it silently.
    for (const po::option& o : parsed.options)
      if (o.string_key.empty())
        throw OptionError("unexpected argument '" + (o.original_tokens.empty() ? "" : o.original_tokens.front()) +
                          "'; allowed: options only (--name value), see --help");
    po::store(parsed, vm);
  } catch (const po::error& e) {
    throw OptionError(e.what());
  }
  return vm;
}

bool isPathOption(const std::string& name) { return name == "model.file" || name == "model.controller_file"; }

bool isPathValue(const std::string& name, const std::string& value) {
  const std::string urdf = ".urdf";
  return isPathOption(name) || (name == "model.robot" && value.size() > urdf.size() &&
                                value.compare(value.size() - urdf.size(), urdf.size(), urdf) == 0);
}

std::string resolveIniPath(const std::string& value, const std::string& ini_path) {
  const std::filesystem::path p(value);
  if (value.empty() || p.is_absolute()) return value;
  const std::filesystem::path folder = std::filesystem::path(ini_path).parent_path();
  return folder.empty() ? value : (folder / p).lexically_normal().string();
}

void storeConfigFile(const std::string& ini_path, const po::options_description& desc, po::variables_map& vm) {
  std::vector<IniEntry> entries = readIni(ini_path);
  checkIniEntries(ini_path, entries, desc);
  po::parsed_options parsed(&desc);
  std::vector<std::pair<std::string, std::string>> origins;
  for (IniEntry& e : entries) {
    if (isPathValue(e.key, e.value)) e.value = resolveIniPath(e.value, ini_path);
    if (!vm.count(e.key)) origins.emplace_back(kOriginPrefix + e.key, ini_path + ":" + std::to_string(e.line));
    parsed.options.emplace_back(e.key, std::vector<std::string>{e.value});
  }
  for (const auto& [key, where] : origins) vm.insert({key, po::variable_value(boost::any(where), false)});
  try {
    po::store(parsed, vm);  // keeps what vm already holds: the command line wins
  } catch (const po::error& e) {
    throw OptionError(ini_path + ": " + e.what());
  }
}

void applyOptions(const po::variables_map& vm, Scenario& s) {
  for (const OptionSpec& spec : optionTable()) {
    auto it = vm.find(spec.name);
    if (it == vm.end() || it->second.empty() || it->second.defaulted()) continue;
    const std::string* text = boost::any_cast<std::string>(&it->second.value());
    if (!text) throw std::logic_error(std::string("option '") + spec.name + "' is not registered as a string");
    setField(s, spec, parseOptionValue(spec, *text, whereOf(vm, spec.name)));
  }
  checkModelFiles(vm, s);
  validateScenario(s);
}

Scenario loadScenarioFile(const std::string& ini_path, const std::string& robot) {
  const po::options_description desc = scenarioOptions();
  po::variables_map vm;
  storeConfigFile(ini_path, desc, vm);
  Scenario s;
  try {
    // The robot's defaults under the file's values (robot_defaults.h): the
    // robot the caller names (its command line), else the file's model.robot.
    const auto it = vm.find("model.robot");
    const bool in_file = it != vm.end() && !it->second.empty();
    s = robotScenario(!robot.empty() || !in_file ? robot : boost::any_cast<std::string>(it->second.value()));
    applyOptions(vm, s);  // values were checked with their lines; only cross-field rules can fail
  } catch (const OptionError& e) {
    const std::string what = e.what();
    if (what.rfind(ini_path + ":", 0) == 0) throw;  // already names the file and line
    throw OptionError(ini_path + ": " + what);
  }
  return s;
}

Scenario robotScenarioOf(const po::variables_map& vm) {
  const auto it = vm.find("model.robot");
  if (it == vm.end() || it->second.empty()) return Scenario{};
  try {
    return robotScenario(boost::any_cast<std::string>(it->second.value()));
  } catch (const OptionError& e) {
    throw OptionError(whereOf(vm, "model.robot") + ": " + e.what());
  }
}

void setOption(Scenario& s, const std::string& name, const std::string& value_text) {
  const OptionSpec* spec = findOption(name);
  if (!spec) throw OptionError("unknown option '" + name + "'");
  setField(s, *spec, parseOptionValue(*spec, value_text, name));
}

std::vector<std::pair<std::string, AttributeValue>> scenarioAttributes(const Scenario& s) {
  std::vector<std::pair<std::string, AttributeValue>> attributes;
  for (const OptionSpec& spec : optionTable()) attributes.emplace_back(spec.name, getField(s, spec));
  return attributes;
}

}  // namespace lwr
