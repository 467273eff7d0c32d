#pragma once
// Internal to experiments/scenario/: the checks and formatting shared by the
// value parser (option_values.cpp), the INI and command-line glue
// (options.cpp) and the cross-field rules (validate_scenario.cpp).
#include <set>
#include <string>

#include "experiments/scenario/options.h"

namespace lwr {

std::string quoted(const std::string& s);
// The shortest text that reads back as v.
std::string formatNumber(double v);
// "allowed: > 0 (N/m^n)", with the value count for vectors: the tail of
// every message about a value, and of its --help line.
std::string allowedText(const OptionSpec& spec);
// A stored value (set in code or parsed) against the row's type and range;
// throws OptionError naming the option.
void checkStored(const OptionSpec& spec, const AttributeValue& value);

// The rules of the obstacle sections (validate_obstacles.cpp), part of validateScenario.
void validateObstacles(Scenario& s);
// The rules of trajectory.type and the waypoint sections (validate_trajectory.cpp), part of validateScenario.
void validateTrajectory(Scenario& s);
// The trajectory options (`trajectory.*`, `waypoint.*`, `waypoint.2.*`, ...) away from their rows' defaults.
std::set<std::string> changedPathOptions(const Scenario& s);
// The obstacle options (`obstacle.*`, `obstacle.2.*`, ...) away from their rows' defaults.
std::set<std::string> changedObstacleOptions(const Scenario& s);

}  // namespace lwr
