// The rules of the trajectory section and the waypoint sections
// (docs/options.md, "Paths"): each trajectory.type reads only its own
// parameters, and a parameter set for a type that has none such is bad
// input, named; the enabled waypoints are 1..N without gaps, their times
// increase and end within trajectory.duration; a quaternion is normalised.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "experiments/scenario/option_fields.h"
#include "experiments/scenario/option_values.h"

namespace lwr {
namespace {

std::string waypointPrefix(int i) { return i == 0 ? "waypoint." : "waypoint." + std::to_string(i + 1) + "."; }

// The trajectory fields that only some types read (the others, q_initial,
// duration, rest_before, rest_after and type, belong to all).
const std::vector<std::pair<std::string, std::vector<std::string>>>& typeFields() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> f = {
      {"trajectory.direction", {"line"}},
      {"trajectory.length", {"line"}},
      {"trajectory.ramp_fraction", {"line"}},
      {"trajectory.cruise_fraction", {"line"}},
      {"trajectory.start_offset", {"line", "waypoints"}},
      {"trajectory.timing", {"waypoints"}},
      {"trajectory.q_final", {"joint"}}};
  return f;
}

void checkTypeFields(const std::set<std::string>& changed, const std::string& type) {
  std::string readers;
  for (const auto& [name, owners] : typeFields())
    for (const std::string& o : owners)
      if (o == type) readers += (readers.empty() ? "" : ", ") + name;
  if (type == "waypoints") readers += ", waypoint.*";
  const std::string tail = "; allowed for " + type + ": " + readers + " (docs/options.md, \"Paths\")";
  for (const auto& [name, owners] : typeFields()) {
    bool owned = false;
    for (const std::string& o : owners) owned = owned || o == type;
    if (!owned && changed.count(name))
      throw OptionError(name + ": set, but trajectory.type " + type + " has no such parameter" + tail);
  }
  if (type == "waypoints") return;
  for (const std::string& name : changed)
    if (name.rfind("waypoint.", 0) == 0)
      throw OptionError(name + ": set, but trajectory.type " + type + " has no waypoints" + tail);
}

void checkWaypointOrientation(const std::set<std::string>& changed, int i, const WaypointConfig& w) {
  const std::string p = waypointPrefix(i);
  for (const char* field : {"rpy", "quaternion"})
    if (w.orientation != field && changed.count(p + field))
      throw OptionError(p + field + ": set, but " + p + "orientation is " + w.orientation +
                        "; allowed: " + p + field + " with " + p + "orientation " + field + " (docs/options.md, \"Paths\")");
}

void checkWaypoints(Scenario& s, const std::set<std::string>& changed) {
  if (!s.waypoint.enabled)
    throw OptionError("waypoint.enabled: false, but trajectory.type waypoints needs waypoint 1; allowed: true, and "
                      "the enabled waypoints 1..N without gaps (docs/options.md, \"Paths\")");
  bool ended = false;
  double previous = 0.0;
  for (int i = 0; i < Scenario::kWaypoints; ++i) {
    WaypointConfig& w = s.waypointAt(i);
    const std::string p = waypointPrefix(i);
    if (!w.enabled) {
      ended = true;
      continue;
    }
    if (ended)
      throw OptionError(p + "enabled: waypoint " + std::to_string(i + 1) + " is enabled but waypoint " +
                        std::to_string(i) + " is not; allowed: the enabled waypoints 1..N without gaps");
    if (i > 0 && !(w.time > previous))
      throw OptionError(p + "time: waypoint " + std::to_string(i + 1) + " at " + formatNumber(w.time) +
                        " s is not after waypoint " + std::to_string(i) + " at " + formatNumber(previous) +
                        " s; allowed: strictly increasing times");
    if (w.time > s.trajectory.duration)
      throw OptionError(p + "time: " + formatNumber(w.time) + " s is after the end of the motion, trajectory.duration = " +
                        formatNumber(s.trajectory.duration) + " s; allowed: (0, trajectory.duration]");
    checkWaypointOrientation(changed, i, w);
    w.quaternion.normalize();  // nonzero: checked against its row
    previous = w.time;
  }
}

}  // namespace

std::set<std::string> changedPathOptions(const Scenario& s) {
  return changedOptions(s, {"trajectory.", "waypoint."});
}

void validateTrajectory(Scenario& s) {
  const std::set<std::string> changed = changedPathOptions(s);
  checkTypeFields(changed, s.trajectory.type);
  if (s.trajectory.type == "waypoints") checkWaypoints(s, changed);
}

}  // namespace lwr
