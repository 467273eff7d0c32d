// A scenario as an INI file (experiments/scenario/scenario_ini.h).
#include "experiments/scenario/scenario_ini.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "experiments/scenario/option_fields.h"
#include "experiments/scenario/option_values.h"
#include "experiments/scenario/options.h"
#include "experiments/scenario/robot_defaults.h"

namespace lwr {

namespace {

std::string valueText(const OptionSpec& spec, const AttributeValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return formatNumber(*d);
  if (const auto* vec = std::get_if<std::vector<double>>(&v)) {
    std::string t;
    for (std::size_t i = 0; i < vec->size(); ++i) t += (i ? "," : "") + formatNumber((*vec)[i]);
    return t;
  }
  const std::string& s = std::get<std::string>(v);
  if (isPathValue(spec.name, s) && !s.empty()) return std::filesystem::absolute(s).lexically_normal().string();
  return s;
}

}  // namespace

std::string scenarioIniText(const Scenario& s, const std::string& comment) {
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  // What loadScenarioFile starts from: the robot's defaults with model.robot
  // (robot_defaults.h), so that a value equal to the table's default but not
  // to the robot's is written too.
  const Scenario defaults = robotScenario(s.model.robot);
  for (const OptionSpec& spec : optionTable()) {
    const AttributeValue v = getField(s, spec);
    const bool robot = std::string(spec.name) == "model.robot" && !s.model.robot.empty();  // names the base
    if (v == getField(defaults, spec) && !robot) continue;
    out << spec.name << " = " << valueText(spec, v) << "\n";
  }
  return out.str();
}

void writeScenarioIni(const Scenario& s, const std::string& path, const std::string& comment) {
  const std::string text = scenarioIniText(s, comment);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": cannot write the scenario file");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write the scenario file (" + ec.message() + ")");
  }
}

}  // namespace lwr
