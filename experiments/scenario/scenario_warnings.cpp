#include "experiments/scenario/scenario_warnings.h"

#include "experiments/scenario/option_values.h"

namespace lwr {
namespace {

std::string ignoredBy(const std::string& option, double value, const std::string& strategy) {
  return option + " = " + formatNumber(value) + " N*m does nothing with strategy " + strategy +
         " (only relax reads it; docs/design.md sec. 5)";
}

// Obstacles 2.. set up but not in the scene (a user who forgot
// `enabled = true` under [obstacle.N]): the first option changed.
void disabledObstacles(const Scenario& s, std::vector<std::string>& out) {
  const std::set<std::string> changed = changedObstacleOptions(s);
  for (int i = 1; i < Scenario::kObstacles; ++i) {
    if (s.obstacleAt(i).enabled) continue;
    const std::string prefix = "obstacle." + std::to_string(i + 1) + ".";
    const auto it = changed.lower_bound(prefix);
    if (it == changed.end() || it->rfind(prefix, 0) != 0) continue;
    out.push_back(*it + " is set, but " + prefix + "enabled is false: obstacle " + std::to_string(i + 1) +
                  " is not in the scene (docs/options.md, \"Obstacles\")");
  }
}

// Waypoints 2.. set up but not on a waypoints path (`enabled = true`
// forgotten under [waypoint.N]): the first option changed. Other types
// refuse any waypoint option (validateTrajectory).
void disabledWaypoints(const Scenario& s, std::vector<std::string>& out) {
  if (s.trajectory.type != "waypoints") return;
  const std::set<std::string> changed = changedPathOptions(s);
  for (int i = 1; i < Scenario::kWaypoints; ++i) {
    if (s.waypointAt(i).enabled) continue;
    const std::string prefix = "waypoint." + std::to_string(i + 1) + ".";
    const auto it = changed.lower_bound(prefix);
    if (it == changed.end() || it->rfind(prefix, 0) != 0) continue;
    out.push_back(*it + " is set, but " + prefix + "enabled is false: waypoint " + std::to_string(i + 1) +
                  " is not on the path (docs/options.md, \"Paths\")");
  }
}

}  // namespace

std::vector<std::string> scenarioWarnings(const Scenario& s) {
  std::vector<std::string> out;
  const MonitorConfig& m = s.monitor;
  const std::string& strategy = s.strategy.kind;
  const bool relax = strategy == "relax";
  if (!relax && m.r_relax > 0.0) out.push_back(ignoredBy("monitor.r_relax", m.r_relax, strategy));
  if (!relax && m.r_abort > 0.0) out.push_back(ignoredBy("monitor.r_abort", m.r_abort, strategy));
  if (m.relax_hysteresis > 0.0 && !(relax && m.r_relax > 0.0))
    out.push_back("monitor.relax_hysteresis = " + formatNumber(m.relax_hysteresis) +
                  " N*m does nothing: nothing relaxes (strategy " + strategy +
                  (relax ? ", monitor.r_relax = 0)" : "; only relax with monitor.r_relax > 0 relaxes)"));
  if (relax && m.r_relax == 0.0 && m.r_abort == 0.0)
    out.push_back("strategy relax without monitor.r_relax and monitor.r_abort is strategy nullspace "
                  "(the same torques, bit for bit; docs/design.md sec. 5)");
  disabledObstacles(s, out);
  disabledWaypoints(s, out);
  return out;
}

bool abortRequested(const Scenario& s) {
  const std::string& k = s.strategy.kind;
  return k == "reflex" || k == "stop" || (k == "relax" && s.monitor.r_abort > 0.0);
}

}  // namespace lwr
