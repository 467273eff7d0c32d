// The rules of the obstacle sections (docs/options.md, "Obstacles"): each
// shape and each motion reads only its own parameters, and a parameter set
// for a shape or motion that has none such is bad input, named; the waypoint
// times increase; the axis and the normal are normalised.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "experiments/scenario/option_fields.h"
#include "experiments/scenario/option_values.h"

namespace lwr {
namespace {

struct Owned {
  const char* field;
  std::vector<std::string> owners;  // the shapes (or motions) that read it
};

// Every shape- or motion-specific field and who reads it; the others
// (enabled, shape, center, stiffness, exponent, damping, motion, intentional) belong to all.
const std::vector<Owned>& shapeFields() {
  static const std::vector<Owned> f = {{"radius", {"sphere", "capsule"}},
                                       {"length", {"capsule"}},
                                       {"axis", {"capsule"}},
                                       {"half_extents", {"box"}},
                                       {"rotation", {"box"}},
                                       {"normal", {"plane"}}};
  return f;
}
const std::vector<Owned>& motionFields() {
  static const std::vector<Owned> f = {{"velocity", {"velocity"}},
                                       {"start_time", {"velocity"}},
                                       {"waypoints", {"waypoints"}},
                                       {"waypoint_times", {"waypoints"}},
                                       {"waypoint_offsets", {"waypoints"}}};
  return f;
}

std::string prefix(int i) { return i == 0 ? "obstacle." : "obstacle." + std::to_string(i + 1) + "."; }

// The fields of `which` that `kind` does not read must keep their defaults.
void checkOwned(const std::set<std::string>& changed, int i, const std::string& kind, const char* kind_option,
                const std::vector<Owned>& which) {
  for (const Owned& o : which) {
    bool owned = false;
    for (const std::string& k : o.owners) owned = owned || k == kind;
    if (owned) continue;
    const std::string name = prefix(i) + o.field;
    if (!changed.count(name)) continue;
    std::string readers;
    for (const Owned& r : which)
      for (const std::string& k : r.owners)
        if (k == kind) readers += (readers.empty() ? "" : ", ") + prefix(i) + r.field;
    throw OptionError(name + ": set, but " + prefix(i) + kind_option + " " + kind + " has no such parameter; allowed for " +
                      kind + ": " + (readers.empty() ? std::string("none") : readers) + " (docs/options.md, \"Obstacles\")");
  }
}

void checkWaypoints(const ObstacleConfig& o, int i) {
  if (o.motion != "waypoints") return;
  for (int w = 1; w < o.waypoints; ++w)
    if (!(o.waypoint_times[w] > o.waypoint_times[w - 1]))
      throw OptionError(prefix(i) + "waypoint_times: waypoint " + std::to_string(w + 1) + " at " +
                        formatNumber(o.waypoint_times[w]) + " s is not after waypoint " + std::to_string(w) + " at " +
                        formatNumber(o.waypoint_times[w - 1]) + " s; allowed: strictly increasing times over the " +
                        std::to_string(o.waypoints) + " waypoints of " + prefix(i) + "waypoints");
}

// A body region (docs/options.md, "Body regions"): a support other than
// rigid needs a region and brings the region's own contact spring; the
// anchor's options belong to `anchored`; a free body starts at its velocity.
void checkRegion(const std::set<std::string>& changed, const ObstacleConfig& o, int i) {
  const std::string p = prefix(i);
  if (o.region_support != "rigid" && o.region == "none")
    throw OptionError(p + "region_support: " + o.region_support + " needs a body region; allowed: rigid with " + p +
                      "region none, or a region (" + p + "region = hand, ...)");
  if (o.region_support != "rigid")
    for (const char* f : {"stiffness", "exponent", "damping"})
      if (changed.count(p + f))
        throw OptionError(p + f + ": set, but " + p + "region_support " + o.region_support +
                          " uses the region's spring k_H (ISO/TS 15066 Table A.3); allowed: " + p +
                          "region_support rigid");
  if (o.region_support != "anchored")
    for (const char* f : {"region_anchor_stiffness", "region_anchor_damping"})
      if (changed.count(p + f))
        throw OptionError(p + f + ": set, but " + p + "region_support is " + o.region_support + "; allowed for: " +
                          p + "region_support anchored");
  if (o.region_support == "free" && (o.motion == "waypoints" || o.start_time != 0.0))
    throw OptionError(p + "region_support: free starts at " + p + "velocity at t = 0; allowed: " + p +
                      "motion fixed, or velocity with " + p + "start_time 0");
}

}  // namespace

std::set<std::string> changedObstacleOptions(const Scenario& s) { return changedOptions(s, {"obstacle."}); }

void validateObstacles(Scenario& s) {
  const std::set<std::string> changed = changedObstacleOptions(s);
  for (int i = 0; i < Scenario::kObstacles; ++i) {
    ObstacleConfig& o = s.obstacleAt(i);
    checkOwned(changed, i, o.shape, "shape", shapeFields());
    checkOwned(changed, i, o.motion, "motion", motionFields());
    checkWaypoints(o, i);
    checkRegion(changed, o, i);
    o.axis.normalize();    // nonzero: checked against its row
    o.normal.normalize();
  }
}

}  // namespace lwr
