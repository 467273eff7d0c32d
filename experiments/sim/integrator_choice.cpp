#include "experiments/sim/integrator_choice.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lwr {

bool usesCvode(const IntegratorConfig& integrator) {
  return integrator.kind == "cvode" || integrator.kind == "cvode-adams";
}

CvodeMethod cvodeMethod(const IntegratorConfig& integrator) {
  if (integrator.kind == "cvode") return CvodeMethod::Bdf;
  if (integrator.kind == "cvode-adams") return CvodeMethod::Adams;
  throw std::invalid_argument("integrator: '" + integrator.kind +
                              "' is not a CVODE method; allowed: cvode, cvode-adams");
}

double maxStep(const IntegratorConfig& integrator, double control_period_s) {
  return integrator.max_step > 0.0 ? std::min(integrator.max_step, control_period_s) : control_period_s;
}

}  // namespace lwr
