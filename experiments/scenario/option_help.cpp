// --help of the scenario options: one line per row of docs/options.md with
// its value syntax, unit, default and allowed range.
#include "experiments/scenario/option_values.h"

namespace po = boost::program_options;

namespace lwr {
namespace {

std::string valueName(const OptionSpec& spec) {
  switch (spec.type) {
    case OptionType::Double: return "NUM";
    case OptionType::Int: return "INT";
    case OptionType::Bool: return "BOOL";
    case OptionType::String: return "TEXT";
    case OptionType::DoubleVector: break;
  }
  return spec.count <= 3 ? "V1,..,V" + std::to_string(spec.count) : "V1,...,V" + std::to_string(spec.count);
}

std::string helpText(const OptionSpec& spec) {
  std::string text = spec.description;
  if (std::string(spec.unit) != "-") text += std::string(" [") + spec.unit + "]";
  const std::string def = *spec.default_text ? spec.default_text : "\"\"";
  return text + "; default " + def + "; " + allowedText(spec);
}

}  // namespace

po::options_description scenarioOptions() {
  po::options_description desc("Scenario options (docs/options.md)", 100, 50);
  for (const OptionSpec& spec : optionTable())
    desc.add_options()(spec.name, po::value<std::string>()->value_name(valueName(spec)), helpText(spec).c_str());
  return desc;
}

}  // namespace lwr
