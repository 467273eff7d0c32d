#pragma once
// Internal to experiments/scenario/: an option's Scenario field, reached
// through the generated visitors (Scenario::visit and each section's visit),
// so no table binds names to fields by hand.
#include <functional>
#include <initializer_list>
#include <set>
#include <string>

#include "experiments/scenario/options.h"

namespace lwr {

// The field of `spec`, as the parser's value (bool as 0/1, vectors as
// std::vector<double>). Throws std::logic_error if no field, or one of
// another type, answers to the row's name.
AttributeValue getField(const Scenario& s, const OptionSpec& spec);
// act(spec, value) for every field, in one pass over the Scenario
// (validateScenario on each case of a grid: getField per row is quadratic).
void forEachField(const Scenario& s, const std::function<void(const OptionSpec&, const AttributeValue&)>& act);
// The options whose names start with one of `prefixes` (e.g. "obstacle.")
// and whose values differ from their rows' defaults.
std::set<std::string> changedOptions(const Scenario& s, std::initializer_list<const char*> prefixes);
// Sets the field of `spec` to a value of parseOptionValue(spec, ...).
void setField(Scenario& s, const OptionSpec& spec, const AttributeValue& value);

}  // namespace lwr
