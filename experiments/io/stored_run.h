#pragma once
// A scenario rebuilt from a run stored in an HDF5 file (lwr-sim --from FILE
// --run NAME): every option of docs/options.md is read from the run group's
// attribute of that name and set through the options API (setOption), then
// the scenario is validated. Running it again reproduces the stored run bit
// for bit (the simulation is deterministic).
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "analysis/run_result.h"
#include "experiments/scenario/scenario.h"

namespace lwr {

struct StoredRun {
  Scenario scenario;
  // The run's other attributes besides status: metrics and parameters that
  // are not options (e.g. lwr-batch's paper_test), by name.
  std::map<std::string, AttributeValue> other_attributes;
};

// Bad input throws InputError (exit 2) naming the file, the run and the
// option: a missing or unreadable file, no such run, a missing option
// attribute or one that is not a valid value of its option, a scenario that
// fails validateScenario.
StoredRun loadStoredRun(const std::string& path, const std::string& run);

// Appends to `rerun` the stored numeric attributes that it does not write
// itself (neither a parameter nor a metric of it): the extra parameters of
// the stored run, so that its attributes are those stored.
void addStoredParameters(const StoredRun& stored, RunResult& rerun);

// The text of a stored value as the options API reads it: numbers in their
// shortest exact decimal form (to_chars), vectors comma-separated.
std::string optionText(const AttributeValue& value);

}  // namespace lwr
