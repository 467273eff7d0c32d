#pragma once
// The integrator section of the scenario (docs/options.md) turned into what
// the two integration loops take: which loop, CVODE's method, the step bound.
#include "experiments/sim/cvode_solver.h"
#include "experiments/sim/integrator_config.h"

namespace lwr {

// integrator cvode | cvode-adams: SUNDIALS CVODE drives the ticks and the
// contact roots itself (cvode_loop.cpp); otherwise a Simbody integrator.
bool usesCvode(const IntegratorConfig& integrator);
// cvode: BDF + Newton + dense; cvode-adams: Adams + fixed point.
// Throws std::invalid_argument for any other kind.
CvodeMethod cvodeMethod(const IntegratorConfig& integrator);
// The largest step: max_step, 0 meaning one control period, and never more
// than one control period (events are seen between steps).
double maxStep(const IntegratorConfig& integrator, double control_period_s);

}  // namespace lwr
