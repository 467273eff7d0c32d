// A robot's own defaults (experiments/scenario/robot_defaults.h).
#include "experiments/scenario/robot_defaults.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "experiments/scenario/option_fields.h"
#include "experiments/scenario/option_values.h"
#include "experiments/scenario/options.h"
#include "model/lwr_parameters.h"
#include "model/sha256.h"
#include "model/urdf_robot.h"

namespace fs = std::filesystem;

namespace lwr {
namespace {

// One [paper_tests] threshold: a finite number >= 0 (0: never, as the options).
double paperThreshold(const IniEntry& e, const std::string& path) {
  double v = 0.0;
  if (parseNumber(e.value, v) != NumberSyntax::Ok || !std::isfinite(v) || v < 0.0)
    throw OptionError(path + ":" + std::to_string(e.line) + ": paper_tests." + e.name + " = '" + e.value +
                      "'; allowed: a number >= 0 (N*m; 0: never)");
  return v;
}

RobotDefaults parseDefaults(const std::string& path) {
  RobotDefaults d;
  d.path = path;
  d.text = readModelFileText(path, "robot defaults file (the URDF's NAME.ini)");
  d.sha256 = sha256Hex(d.text);
  Scenario probe;  // every value is checked here, so that a bad line names its file and line
  for (const IniEntry& e : parseIni(d.text, path)) {
    const std::string where = path + ":" + std::to_string(e.line) + ": ";
    if (e.section == "paper_tests") {
      if (e.name == "r_relax") d.paper_r_relax = paperThreshold(e, path);
      else if (e.name == "r_abort") d.paper_r_abort = paperThreshold(e, path);
      else throw OptionError(where + "unknown [paper_tests] setting '" + e.name + "'; allowed: r_relax, r_abort");
      continue;
    }
    const OptionSpec* spec = findOption(e.key);
    if (!spec) throw OptionError(where + "unknown option '" + e.key + "'");
    if (e.key == "name" || e.key.rfind("model.", 0) == 0)
      throw OptionError(where + e.key + ": not allowed in a robot's defaults (the robot names itself); allowed: "
                                        "the other options of docs/options.md and [paper_tests]");
    setField(probe, *spec, parseOptionValue(*spec, e.value, where + e.key));
    d.options.push_back(e);
  }
  if (d.paper_r_abort > 0.0 && !(d.paper_r_abort > d.paper_r_relax))
    throw OptionError(path + ": paper_tests.r_abort = " + formatNumber(d.paper_r_abort) +
                      " N*m is not above paper_tests.r_relax = " + formatNumber(d.paper_r_relax) +
                      " N*m; allowed: > r_relax (the paper's test 3)");
  return d;
}

}  // namespace

std::string robotDefaultsFile(const std::string& robot) {
  if (robot.empty()) return "";
  std::string side;
  try {
    side = robotSideFile(robot);
  } catch (const ParameterError& e) {
    throw OptionError(e.what());
  }
  return fs::path(side).replace_extension(".ini").string();
}

const RobotDefaults& loadRobotDefaults(const std::string& robot) {
  static const RobotDefaults none;
  const std::string path = robotDefaultsFile(robot);
  if (path.empty() || !fs::exists(path)) return none;
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<const RobotDefaults>> cache;  // stable addresses
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(path);
  if (it == cache.end()) it = cache.emplace(path, std::make_unique<const RobotDefaults>(parseDefaults(path))).first;
  return *it->second;
}

void applyRobotDefaults(Scenario& s) {
  const RobotDefaults& d = loadRobotDefaults(s.model.robot);
  for (const IniEntry& e : d.options)
    setField(s, *findOption(e.key), parseOptionValue(*findOption(e.key), e.value, d.path + ": " + e.key));
  s.robot_defaults = d.path;
  s.paper_r_relax = d.paper_r_relax;
  s.paper_r_abort = d.paper_r_abort;
}

Scenario robotScenario(const std::string& robot) {
  Scenario s;
  if (robot.empty()) return s;
  s.model.robot = robot;
  applyRobotDefaults(s);
  return s;
}

}  // namespace lwr
