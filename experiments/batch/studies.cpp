// The built-in studies: experiments/studies/<name>.ini, embedded byte for
// byte by cmake/embed_studies.cmake into studies.inc.
#include <string>
#include <utility>
#include <vector>

#include "experiments/batch/grid.h"
#include "experiments/scenario/option_error.h"

namespace lwr {
namespace {

#include "studies.inc"

}  // namespace

std::vector<std::string> builtinStudies() {
  std::vector<std::string> names;
  for (const auto& [name, text] : kEmbeddedStudies) names.push_back(name);
  return names;
}

std::string builtinStudyText(const std::string& name) {
  for (const auto& [study, text] : kEmbeddedStudies)
    if (study == name) return text;
  std::string allowed;
  for (const std::string& s : builtinStudies()) allowed += (allowed.empty() ? "" : ", ") + s;
  allowed += ", claims, pipeline";  // built in code, not from a grid file (claims_study.h, pipeline_study.h)
  throw OptionError("--study: '" + name + "' is not a built-in study; allowed: " + allowed);
}

}  // namespace lwr
