#include "experiments/sim/runner.h"

#include <optional>

#include "analysis/metrics.h"
#include "analysis/model_files.h"
#include "analysis/run_warnings.h"
#include "model/urdf_robot.h"
#include "experiments/scenario/options.h"
#include "experiments/scenario/robot_defaults.h"
#include "experiments/scenario/scenario_warnings.h"
#include "experiments/sim/iso15066_run.h"
#include "experiments/sim/simulator.h"
#include "experiments/sim/start_checks.h"
#include "experiments/sim/threshold_calibration_run.h"
#include "strategies/collision_monitor.h"

namespace lwr {

LwrParameters loadScenarioModel(const Scenario& scenario) {
  if (!scenario.model.robot.empty()) return loadRobot(scenario.model.robot);
  const std::string& file = scenario.model.file;
  return loadLwrParameters(file.empty() ? defaultModelFile() : file);
}

LwrParameters loadControllerModel(const Scenario& scenario) {
  const ModelConfig& m = scenario.model;
  const std::string& file = !m.controller_file.empty() ? m.controller_file
                            : !m.file.empty()          ? m.file
                                                       : defaultModelFile();
  LoadOptions options;
  options.dynamics_set = m.controller_dynamics;
  options.allow_physically_inconsistent = true;  // the controller's model, never the plant's
  // The robot's own model unless model.controller_file names another
  // (validateScenario: only its one dynamics set).
  LwrParameters p = !m.robot.empty() && m.controller_file.empty() ? loadRobot(m.robot) : loadLwrParameters(file, options);
  for (LinkInertial& link : p.links) {
    link.mass_kg *= m.controller_mass_scale;
    link.inertia_com_kg_m2 *= m.controller_mass_scale;
  }
  return p;
}

namespace {

WarningContext warningContext(const Scenario& scenario, const LwrParameters& params) {
  WarningContext w;
  w.q_min_rad = params.q_min_rad;
  w.q_max_rad = params.q_max_rad;
  w.qd_max_rad_per_s = params.qd_max_rad_per_s;
  w.tau_max_Nm = params.tau_max_Nm;
  w.checks = scenario.checks;
  w.saturation_clips = scenario.control.saturation;
  w.abort_requested = abortRequested(scenario);
  return w;
}

// The warnings of the settings and of the record (docs/design.md sec. 12),
// stored as the attribute `warnings` and the metric num_warnings; with
// checks.strict the first one fails a run that was ok.
void attachWarnings(const Scenario& scenario, const LwrParameters& params, RunResult& run) {
  const WarningContext ctx = warningContext(scenario, params);
  std::vector<std::string> warnings = scenarioWarnings(scenario);
  for (std::string& w : runWarnings(run, run.metrics, ctx)) warnings.push_back(std::move(w));
  for (auto& m : jointLimitMetrics(run, ctx)) run.metrics.push_back(std::move(m));
  run.metrics.emplace_back("num_warnings", static_cast<double>(warnings.size()));
  run.text_metrics.emplace_back("warnings", joinWarnings(warnings));
  if (scenario.checks.strict && !warnings.empty() && run.status.ok())
    run.status = RunStatus::failure("strict: " + warnings.front());
}

// The robot's defaults file the scenario was built on, stored like a model
// file (docs/schema.md, "Model files"); "" without one.
void recordRobotDefaults(RunResult& run, const Scenario& scenario) {
  std::string sha;
  if (!scenario.robot_defaults.empty()) {
    const RobotDefaults& d = loadRobotDefaults(scenario.model.robot);
    run.model_files.push_back({d.path, d.sha256, d.text});
    sha = d.sha256;
  }
  run.parameters.emplace_back(kRobotDefaultsHashAttribute, sha);
}

}  // namespace

RunResult runScenario(const Scenario& given, const StrategyFactory& strategy) {
  const LwrParameters params = loadScenarioModel(given);
  const LwrParameters controller = loadControllerModel(given);
  checkStart(given, params, controller);  // bad input: throws
  // monitor.calibration: the thresholds of a collision-free run first (docs/design.md sec. 5).
  std::optional<Calibration> cal;
  if (given.monitor.calibration != "off") cal = calibrateThresholds(given, params, controller);
  const Scenario& scenario = cal ? cal->calibrated : given;
  SimulationStats stats;
  RunResult run = simulateRun(scenario, params, controller, &stats, strategy);
  run.parameters = scenarioAttributes(scenario);
  if (cal) addCalibrationAttributes(cal->fit, run);
  recordModelFiles(run, params, controller);  // docs/schema.md, "Model files"
  recordRobotDefaults(run, given);
  MetricsContext ctx = makeMetricsContext(params.qd_max_rad_per_s, params.q_min_rad, params.q_max_rad,
                                          params.tau_max_Nm);
  ctx.contact_point_speed_m_per_s = &run.contact_point_speed;
  ctx.r_low_Nm = detectionThresholds(scenario.monitor);  // the run's own thresholds (run.r_low has them per tick)
  ctx.spike_ticks = scenario.monitor.spike_ticks;
  ctx.spike_filter = spikeFilterKind(scenario.monitor.spike_filter);
  ctx.observer_K_I_per_s = scenario.observer.K_I;
  for (int i = 0; i < static_cast<int>(kMaxObstacles); ++i)
    ctx.obstacle_intentional[static_cast<std::size_t>(i)] = scenario.obstacleAt(i).intentional;
  run.metrics = computeMetrics(run, ctx);
  run.metrics.emplace_back("integrator_steps", static_cast<double>(stats.steps));
  run.metrics.emplace_back("integrator_realizations", static_cast<double>(stats.realizations));
  run.text_metrics.emplace_back("links_hit", linksHitString(run));
  // The plant's model (rotor inertias scaled as the plant's): m_u of the verdict.
  appendIso15066(iso15066Verdict(run, run.metrics, iso15066Context(scenario, scaledParameters(params, scenario.model), run, run.metrics)), run);
  attachWarnings(scenario, params, run);
  return run;
}

std::vector<Scenario> paperTests(const Scenario& base) {
  std::vector<Scenario> tests(3, base);
  for (int i = 0; i < 3; ++i) {
    tests[i].name = "test" + std::to_string(i + 1);
    tests[i].strategy.kind = "relax";  // eq. (26), sec. VI
  }
  // Test 1 is relax without thresholds, which is nullspace bit for bit
  // (eq. 24); named so, it carries no "setting that does nothing" warning.
  tests[0].strategy.kind = "nullspace";
  tests[0].monitor.r_relax = 0.0;  // test 1: no r_relax, no r_abort
  tests[0].monitor.r_abort = 0.0;
  // The LWR's r_relax = 3 N·m (test 2) and r_abort = 4 N·m (test 3) unless
  // the robot's defaults give its own (experiments/scenario/robot_defaults.h).
  tests[1].monitor.r_relax = base.paper_r_relax;  // test 2: r_relax only
  tests[1].monitor.r_abort = 0.0;
  tests[2].monitor.r_relax = base.paper_r_relax;  // test 3: r_relax and r_abort
  tests[2].monitor.r_abort = base.paper_r_abort;
  return tests;
}

}  // namespace lwr
