#include "experiments/sim/runner.h"

#include "analysis/metrics.h"
#include "analysis/model_files.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/simulator.h"
#include "strategies/collision_monitor.h"

namespace lwr {

LwrParameters loadScenarioModel(const Scenario& scenario) {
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
  LwrParameters p = loadLwrParameters(file, options);
  for (LinkInertial& link : p.links) {
    link.mass_kg *= m.controller_mass_scale;
    link.inertia_com_kg_m2 *= m.controller_mass_scale;
  }
  return p;
}

RunResult runScenario(const Scenario& scenario) {
  const LwrParameters params = loadScenarioModel(scenario);
  const LwrParameters controller = loadControllerModel(scenario);
  SimulationStats stats;
  RunResult run = simulateRun(scenario, params, controller, &stats);
  run.parameters = scenarioAttributes(scenario);
  recordModelFiles(run, params, controller);  // docs/schema.md, "Model files"
  MetricsContext ctx = makeMetricsContext(params.qd_max_rad_per_s, params.q_min_rad, params.q_max_rad,
                                          params.tau_max_Nm);
  ctx.contact_point_speed_m_per_s = &run.contact_point_speed;
  ctx.r_low_Nm = detectionThresholds(scenario.monitor);  // the run's own thresholds
  run.metrics = computeMetrics(run, ctx);
  run.metrics.emplace_back("integrator_steps", static_cast<double>(stats.steps));
  run.metrics.emplace_back("integrator_realizations", static_cast<double>(stats.realizations));
  run.text_metrics.emplace_back("links_hit", linksHitString(run));
  return run;
}

std::vector<Scenario> paperTests(const Scenario& base) {
  std::vector<Scenario> tests(3, base);
  for (int i = 0; i < 3; ++i) {
    tests[i].name = "test" + std::to_string(i + 1);
    tests[i].strategy.kind = "relax";  // eq. (26), sec. VI
  }
  tests[0].monitor.r_relax = 0.0;  // test 1: no r_relax, no r_abort
  tests[0].monitor.r_abort = 0.0;
  tests[1].monitor.r_relax = 3.0;  // test 2: r_relax = 3 N·m
  tests[1].monitor.r_abort = 0.0;
  tests[2].monitor.r_relax = 3.0;  // test 3: r_relax = 3, r_abort = 4 N·m
  tests[2].monitor.r_abort = 4.0;
  return tests;
}

}  // namespace lwr
