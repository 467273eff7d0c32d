#pragma once
// A scenario written back as an INI file of table options (docs/options.md,
// "Syntax"), the form lwr-sim --scenario and loadScenarioFile read: every
// option whose value differs from the default (with model.robot: that robot's
// defaults, experiments/scenario/robot_defaults.h), numbers in their shortest
// exact text (so the file reads back to the same Scenario bit for bit), path
// options made absolute (the file may be written to another folder).
#include <string>

#include "experiments/scenario/scenario.h"

namespace lwr {

// The INI text; `comment` (may be several lines) goes first as `#` lines.
std::string scenarioIniText(const Scenario& s, const std::string& comment = "");

// Writes scenarioIniText to `path` through a temporary file in the same
// folder and a rename, so a failed write leaves no half-written file.
// Throws std::runtime_error when the file cannot be written.
void writeScenarioIni(const Scenario& s, const std::string& path, const std::string& comment = "");

}  // namespace lwr
