#include "experiments/io/stored_run.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "analysis/hdf5_reader.h"
#include "analysis/model_files.h"
#include "experiments/scenario/options.h"
#include "experiments/scenario/robot_defaults.h"
#include "model/sha256.h"
#include "model/urdf_robot.h"

namespace lwr {
namespace {

std::string numberText(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, r.ptr);
}

std::map<std::string, AttributeValue> runAttributes(const std::string& path, const std::string& run,
                                                    const std::string& where) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(where + ": no such file");
  std::vector<std::string> runs;
  try {
    runs = listRuns(path);
  } catch (const std::exception& e) {
    throw InputError(where + ": not a file of lwr-sim or lwr-batch (" + e.what() + ")");
  }
  if (std::find(runs.begin(), runs.end(), run) == runs.end()) {
    std::string names;
    for (std::size_t i = 0; i < runs.size() && i < 6; ++i) names += (i ? ", " : "") + runs[i];
    if (runs.size() > 6) names += ", ... (" + std::to_string(runs.size()) + " runs)";
    throw InputError(where + ": no run '" + run + "'; allowed: " + (names.empty() ? "none" : names));
  }
  try {
    return readRun(path, run).attributes;
  } catch (const std::exception& e) {
    throw InputError(where + ": " + e.what());
  }
}

// The text of the file at `path`, or nullopt when it cannot be read.
std::optional<std::string> fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// The model file the run used for `option` (its path as the runner loads
// it, experiments/sim/runner.cpp) against the copy its hash names.
void checkModelFile(const std::string& path, const std::string& where, const char* hash_attribute,
                    const std::string& option, const std::string& file, const std::vector<ModelFileUse>& stored,
                    std::set<std::string>& substituted, StoredRun& out) {
  const auto it = out.other_attributes.find(hash_attribute);
  if (it == out.other_attributes.end()) return;  // written before runs named their model files
  const std::string* sha = std::get_if<std::string>(&it->second);
  const auto copy = std::find_if(stored.begin(), stored.end(),
                                 [&](const ModelFileUse& m) { return sha && m.sha256 == *sha; });
  if (copy == stored.end())
    throw InputError(where + ": the run's " + hash_attribute + " names no entry of /model_files in " + path);
  if (sha256Hex(copy->content) != *sha)
    throw InputError(where + ": /model_files/" + *sha + " in " + path + " does not have that SHA-256 (damaged file)");
  const std::optional<std::string> now = fileText(file);
  if (now && sha256Hex(*now) == *sha) return;
  if (!substituted.insert(file).second) return;  // plant and controller: one file, one note
  out.substitutions.push_back(std::make_shared<ModelFileSubstitution>(file, copy->content));
  const std::string source = " the run is rebuilt from the copy stored in " + path + " (/model_files/" + *sha + ")";
  out.notes.push_back(option + " '" + file + "' " +
                      (now ? "has changed since the run (SHA-256 now " + sha256Hex(*now) + ", then " + *sha + ");"
                           : "is missing;") +
                      source);
}

}  // namespace

std::string optionText(const AttributeValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return numberText(*d);
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  std::string text;
  for (const double v : std::get<std::vector<double>>(value)) text += (text.empty() ? "" : ",") + numberText(v);
  return text;
}

StoredRun loadStoredRun(const std::string& path, const std::string& run) {
  const std::string where = "--from " + path + " --run " + run;
  StoredRun out;
  out.other_attributes = runAttributes(path, run, where);
  for (const OptionSpec& spec : optionTable()) {
    const auto it = out.other_attributes.find(spec.name);
    if (it == out.other_attributes.end())
      throw InputError(where + ": the run has no attribute " + spec.name + " (written by another version?)");
    try {
      setOption(out.scenario, spec.name, optionText(it->second));
    } catch (const OptionError& e) {
      throw InputError(where + ": attribute " + e.what());
    }
    out.other_attributes.erase(it);
  }
  out.other_attributes.erase("status");
  std::vector<ModelFileUse> stored;
  try {
    stored = readModelFiles(path);
  } catch (const std::exception& e) {
    throw InputError(where + ": " + e.what());
  }
  const ModelConfig& m = out.scenario.model;
  std::set<std::string> substituted;
  // With model.robot the plant's model file is the robot's side file, and its
  // URDF is checked by its own hash at the path the run stored.
  const std::string plant = !m.robot.empty() ? robotSideFile(m.robot) : m.file.empty() ? defaultModelFile() : m.file;
  const std::string controller = !m.controller_file.empty() ? m.controller_file : plant;
  checkModelFile(path, where, kModelFileHashAttribute,
                 !m.robot.empty() ? "model.robot's side file" : m.file.empty() ? "the shipped model file" : "model.file",
                 plant, stored, substituted, out);
  const auto urdf_hash = out.other_attributes.find(kUrdfHashAttribute);
  if (!m.robot.empty() && urdf_hash != out.other_attributes.end()) {
    const std::string* sha = std::get_if<std::string>(&urdf_hash->second);
    const auto copy = std::find_if(stored.begin(), stored.end(),
                                   [&](const ModelFileUse& u) { return sha && u.sha256 == *sha; });
    checkModelFile(path, where, kUrdfHashAttribute, "model.robot's URDF", copy == stored.end() ? "" : copy->path,
                   stored, substituted, out);
  }
  // The robot's defaults file the run was built on: the rerun records it again.
  const auto defaults_hash = out.other_attributes.find(kRobotDefaultsHashAttribute);
  const std::string* defaults_sha =
      defaults_hash == out.other_attributes.end() ? nullptr : std::get_if<std::string>(&defaults_hash->second);
  if (!m.robot.empty() && defaults_sha && !defaults_sha->empty()) {
    out.scenario.robot_defaults = robotDefaultsFile(m.robot);
    checkModelFile(path, where, kRobotDefaultsHashAttribute, "model.robot's defaults file",
                   out.scenario.robot_defaults, stored, substituted, out);
  }
  checkModelFile(path, where, kControllerFileHashAttribute,
                 m.controller_file.empty() ? "the controller's model file" : "model.controller_file", controller, stored,
                 substituted, out);
  try {
    validateScenario(out.scenario);
  } catch (const OptionError& e) {
    throw InputError(where + ": " + e.what());
  }
  return out;
}

void addStoredParameters(const StoredRun& stored, RunResult& rerun) {
  auto written = [&](const std::string& name) {
    auto named = [&](const auto& entry) { return entry.first == name; };
    return std::any_of(rerun.parameters.begin(), rerun.parameters.end(), named) ||
           std::any_of(rerun.metrics.begin(), rerun.metrics.end(), named) ||
           std::any_of(rerun.text_metrics.begin(), rerun.text_metrics.end(), named);
  };
  for (const auto& [name, value] : stored.other_attributes)
    if (std::holds_alternative<double>(value) && !written(name)) rerun.parameters.emplace_back(name, value);
}

}  // namespace lwr
