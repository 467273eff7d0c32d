#include "experiments/io/stored_run.h"

#include <algorithm>
#include <charconv>
#include <filesystem>

#include "analysis/hdf5_reader.h"
#include "experiments/scenario/options.h"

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
