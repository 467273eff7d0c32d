#pragma once
// The calibration of the detection thresholds from a collision-free run of
// the same scenario (docs/design.md sec. 5, "Calibration"): the run, the
// threshold inputs recomputed from its record, the fit of
// strategies/threshold_calibration.h, and the fit as an INI fragment of
// [monitor] keys and as run attributes (docs/schema.md, "The calibration").
#include <string>
#include <vector>

#include "analysis/run_result.h"
#include "experiments/scenario/scenario.h"
#include "model/lwr_parameters.h"
#include "strategies/threshold_calibration.h"

namespace lwr {

// The calibration run of `sc`: the same path, sensors, model error and
// friction, without the obstacle and the disturbance (nothing external),
// strategy none (a false alarm must not change the motion; without a
// detection every strategy's torque is none's), r_relax = r_abort = 0,
// calibration off, sensors.seed + 1 (a noise draw the evaluated run does not
// see), named NAME_calibration.
Scenario calibrationScenario(const Scenario& sc);

// What the thresholds follow at each row of a run, as its controller computed
// them (experiments/sim/controller_tick.cpp): the measured q̇ (the true q̇
// with ideal sensors), τ_model = the τ of the previous row (0 at row 0), and
// q̈_ref = M̂⁻¹(τ_model − Ĉq̇ − ĝ) of the controller's model at the measured
// state.
std::vector<ThresholdInputs> recordedThresholdInputs(const RunResult& run, const Scenario& sc,
                                                     const LwrParameters& controller);

struct Calibration {
  ThresholdFit fit;
  Scenario calibrated;  // sc with calibratedMonitor(sc.monitor, fit)
  RunResult run;        // the calibration run (its record, no metrics)
};

// Runs calibrationScenario(sc) and fits sc.monitor.calibration (static |
// dynamic) over all its rows with sc.monitor.calibration_safety. Throws
// OptionError (monitor.calibration) if the calibration run fails, or if the
// calibrated thresholds break the rules of validateScenario (r_relax above
// max r_low).
Calibration calibrateThresholds(const Scenario& sc, const LwrParameters& plant, const LwrParameters& controller);

// The fragment a user keeps: a [monitor] section with r_low, r_low_qd,
// r_low_qdd, r_low_tau (shortest exact numbers, so it reads back bit for
// bit), r_low_scale = 1 and calibration = off, after `#` lines giving the
// fit per joint (coefficients before the safety factor, RMS residual, shift,
// max |r|, ticks, safety factor).
std::string calibrationFragment(const Calibration& cal);

// The fit as attributes of `run` (calibration.*, docs/schema.md).
void addCalibrationAttributes(const ThresholdFit& fit, RunResult& run);

}  // namespace lwr
