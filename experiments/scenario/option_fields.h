#pragma once
// Internal to experiments/scenario/: an option's Scenario field, reached
// through the generated visitors (Scenario::visit and each section's visit),
// so no table binds names to fields by hand.
#include "experiments/scenario/options.h"

namespace lwr {

// The field of `spec`, as the parser's value (bool as 0/1, vectors as
// std::vector<double>). Throws std::logic_error if no field, or one of
// another type, answers to the row's name.
AttributeValue getField(const Scenario& s, const OptionSpec& spec);
// Sets the field of `spec` to a value of parseOptionValue(spec, ...).
void setField(Scenario& s, const OptionSpec& spec, const AttributeValue& value);

}  // namespace lwr
