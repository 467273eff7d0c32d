// validateScenario: every field against its row of docs/options.md, then the
// rules between fields, which no single row can state.
#include <algorithm>

#include "experiments/scenario/option_fields.h"
#include "experiments/scenario/option_values.h"
#include "strategies/collision_monitor.h"

namespace lwr {
namespace {

// The controller holds its torque over a period; a longer step would skip ticks.
void checkMaxStep(const Scenario& s) {
  const double period = s.controlPeriod();
  const double max_step = s.integrator.max_step;
  if (max_step > 0.0 && max_step > period * (1.0 + 1e-12))
    throw OptionError("integrator.max_step: " + formatNumber(max_step) +
                      " s is longer than one control period (1/control.rate = " + formatNumber(period) +
                      " s); allowed: 0 (one period) or <= " + formatNumber(period) + " s");
}

// CVODE integrates y = (q, q̇) of the joints; it cannot project the rotor
// constraints. The implicit armature is the same ODE, q̈ = (M + B)⁻¹(...).
void checkCvodeRotors(const Scenario& s) {
  const std::string& kind = s.integrator.kind;
  if ((kind == "cvode" || kind == "cvode-adams") && s.plant.rotor_model != "implicit")
    throw OptionError("integrator: " + kind + " cannot project the constraints of plant.rotor_model " +
                      quoted(s.plant.rotor_model) + "; allowed with cvode: plant.rotor_model implicit (the same ODE)");
}

// The paper's ordering of the thresholds (sec. V): r_relax > max r_low, r_abort > r_relax.
void checkThresholdOrder(const MonitorConfig& m) {
  const double low = detectionThresholds(m).maxCoeff();
  if (m.r_relax > 0.0 && !(m.r_relax > low))
    throw OptionError("monitor.r_relax: " + formatNumber(m.r_relax) +
                      " N*m; allowed: 0 (none) or > max monitor.r_low (times monitor.r_low_scale) = " +
                      formatNumber(low) + " N*m");
  const double floor = m.r_relax > 0.0 ? m.r_relax : low;
  if (m.r_abort > 0.0 && !(m.r_abort > floor))
    throw OptionError("monitor.r_abort: " + formatNumber(m.r_abort) +
                      " N*m is not above monitor.r_relax (or max monitor.r_low) = " + formatNumber(floor) +
                      " N*m; allowed: 0 (none) or > " + formatNumber(floor) + " N*m");
}

void checkExplicitFilter(const Scenario& s) {
  const double gain = s.observer.K_I.maxCoeff() * s.controlPeriod();
  if (s.observer.filter == "explicit" && gain >= 2.0)
    throw OptionError("observer.K_I: K_I/control.rate = " + formatNumber(gain) +
                      " makes the explicit filter unstable; allowed: < 2 (or observer.filter exact|implicit)");
}

}  // namespace

void validateScenario(Scenario& s) {
  // Fields may have been set in code, not only through the parser.
  for (const OptionSpec& spec : optionTable()) checkStored(spec, getField(s, spec));
  if (s.name.find('/') != std::string::npos)
    throw OptionError("name: " + quoted(s.name) + " contains '/'; allowed: non-empty, no / (HDF5 group name)");
  s.trajectory.direction.normalize();  // nonzero was checked above
  checkMaxStep(s);
  checkCvodeRotors(s);
  checkThresholdOrder(s.monitor);
  checkExplicitFilter(s);
}

}  // namespace lwr
