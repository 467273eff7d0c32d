#pragma once
// Settings that do nothing (docs/design.md sec. 5 and sec. 12): options that
// the scenario's strategy never reads. They are reported as warnings of the
// run, not refused, because grids legitimately vary the strategy with fixed
// thresholds (experiments/examples/stiffness_strategies.ini): the cases that
// ignore them say so in their `warnings` attribute.
//  - monitor.r_relax, monitor.r_abort > 0 with a strategy other than relax;
//  - monitor.relax_hysteresis > 0 where nothing relaxes (a strategy other
//    than relax, or monitor.r_relax = 0);
//  - strategy relax with monitor.r_relax = 0 and monitor.r_abort = 0: the
//    same torques as nullspace, bit for bit.
#include <string>
#include <vector>

#include "experiments/scenario/scenario.h"

namespace lwr {

// One line per setting that does nothing, in the order above; empty if none.
std::vector<std::string> scenarioWarnings(const Scenario& s);

// Whether the scenario may abandon the task on purpose: strategies reflex and
// stop (on detection), relax with monitor.r_abort > 0. Then an incomplete
// task is no warning.
bool abortRequested(const Scenario& s);

}  // namespace lwr
