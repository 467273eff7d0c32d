#pragma once
// A scenario rebuilt from a run stored in an HDF5 file (lwr-sim --from FILE
// --run NAME): every option of docs/options.md is read from the run group's
// attribute of that name and set through the options API (setOption), then
// the scenario is validated. Running it again reproduces the stored run bit
// for bit (the simulation is deterministic).
//
// The model files: a run names the texts it used by hash (model.file_sha256,
// model.controller_file_sha256; docs/schema.md, "Model files"). When the file
// at the stored path is gone or its text changed since the run, the stored
// copy stands in for it (ModelFileSubstitution, as long as the StoredRun
// lives) and a note says so; the rerun is then still the stored run.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "analysis/run_result.h"
#include "experiments/scenario/scenario.h"
#include "model/lwr_parameters.h"

namespace lwr {

struct StoredRun {
  Scenario scenario;
  // The run's other attributes besides status: metrics and parameters that
  // are not options (e.g. lwr-batch's paper_test), by name.
  std::map<std::string, AttributeValue> other_attributes;
  // Stored model files standing in for changed or missing ones, while this lives.
  std::vector<std::shared_ptr<ModelFileSubstitution>> substitutions;
  // One line per model file that changed or is missing, for the user.
  std::vector<std::string> notes;
};

// Bad input throws InputError (exit 2) naming the file, the run and the
// option: a missing or unreadable file, no such run, a missing option
// attribute or one that is not a valid value of its option, a scenario that
// fails validateScenario, a model-file hash that names no stored copy (or
// one whose text does not have that hash).
StoredRun loadStoredRun(const std::string& path, const std::string& run);

// Appends to `rerun` the stored numeric attributes that it does not write
// itself (neither a parameter nor a metric of it): the extra parameters of
// the stored run, so that its attributes are those stored.
void addStoredParameters(const StoredRun& stored, RunResult& rerun);

// The text of a stored value as the options API reads it: numbers in their
// shortest exact decimal form (to_chars), vectors comma-separated.
std::string optionText(const AttributeValue& value);

}  // namespace lwr
