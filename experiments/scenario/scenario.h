#pragma once
// One simulated case: every parameter of a run, SI units. Each member but
// `name` is one section of docs/options.md (the "Sections" table there): a
// struct generated from the option table by cmake/gen_options.py, whose
// fields are named like the options (`obstacle.stiffness` is
// `obstacle.stiffness`) and carry the table's defaults (the paper's, De Luca &
// Ferrajoli 2008, sec. VI). Each section is the type its component takes.
#include <array>
#include <string>

#include "experiments/scenario/sections.h"

namespace lwr {

struct Scenario {
  std::string name = "run";  // option `name`: the HDF5 group /runs/<name>
  // monitor.r_low was set by an option, not left at its default: without it,
  // with model.robot the thresholds are 1 % of that robot's effort limits
  // (validateScenario; docs/options.md). Not an option, not stored.
  bool r_low_given = false;
  // The robot's defaults file applied to this scenario (experiments/scenario/
  // robot_defaults.h; "" none) and its thresholds of the paper's tests 2 and 3
  // (paperTests(); the LWR's 3 and 4 N*m by default). Not options: the run
  // stores the file itself (docs/schema.md, "Model files").
  std::string robot_defaults;
  double paper_r_relax = 3.0, paper_r_abort = 4.0;
#define LWR_SCENARIO_MEMBER(Struct, member) Struct member;
  LWR_SCENARIO_SECTIONS(LWR_SCENARIO_MEMBER)  // one member per section, named like it
#undef LWR_SCENARIO_MEMBER
  // Instances 2.. of an indexed section (`[obstacle.2]` ...; docs/options.md,
  // "Sections"): not enabled unless a scenario says so.
#define LWR_SCENARIO_EXTRA(Struct, member, n) \
  std::array<Struct, n - 1> member##_extra = makeExtra<Struct, n - 1>();
  LWR_SCENARIO_INDEXED_SECTIONS(LWR_SCENARIO_EXTRA)
#undef LWR_SCENARIO_EXTRA

  // Obstacle i, 0-based (0 is `obstacle`, i the section `[obstacle.<i+1>]`).
  static constexpr int kObstacles = ObstacleConfig::kInstances;
  static_assert(kObstacles == kMaxObstacles, "model/types.h kMaxObstacles must match the obstacle section's instances");
  const ObstacleConfig& obstacleAt(int i) const { return i == 0 ? obstacle : obstacle_extra[static_cast<std::size_t>(i - 1)]; }
  ObstacleConfig& obstacleAt(int i) { return i == 0 ? obstacle : obstacle_extra[static_cast<std::size_t>(i - 1)]; }

  // Waypoint i of a waypoints path, 0-based (0 is `waypoint`, i the section
  // `[waypoint.<i+1>]`; docs/options.md, "Paths").
  static constexpr int kWaypoints = WaypointConfig::kInstances;
  const WaypointConfig& waypointAt(int i) const { return i == 0 ? waypoint : waypoint_extra[static_cast<std::size_t>(i - 1)]; }
  WaypointConfig& waypointAt(int i) { return i == 0 ? waypoint : waypoint_extra[static_cast<std::size_t>(i - 1)]; }

  // The controller's period 1/control.rate (s).
  double controlPeriod() const { return 1.0 / control.rate; }
  // Rest + motion + rest (s): the simulated time of the run. Not
  // trajectory.duration, which is the motion time alone.
  double totalDuration() const { return trajectory.rest_before + trajectory.duration + trajectory.rest_after; }

  // Calls v(option_name, field) for every option, section by section (the
  // table's order within a section); test_option_sections checks that every
  // row of docs/options.md is reached exactly once.
  template <class V>
  void visit(V&& v) { visitFields(*this, v); }
  template <class V>
  void visit(V&& v) const { visitFields(*this, v); }

 private:
  template <class Struct, std::size_t N>
  static std::array<Struct, N> makeExtra() {
    std::array<Struct, N> a;
    a.fill(Struct::extraInstance());
    return a;
  }
  template <class S, class V>
  static void visitFields(S& s, V& v) {
    v("name", s.name);
#define LWR_SCENARIO_VISIT(Struct, member) s.member.visit(v);
    LWR_SCENARIO_SECTIONS(LWR_SCENARIO_VISIT)
#undef LWR_SCENARIO_VISIT
#define LWR_SCENARIO_VISIT_EXTRA(Struct, member, n) \
  for (int i = 1; i < n; ++i) s.member##_extra[static_cast<std::size_t>(i - 1)].visit(v, i);
    LWR_SCENARIO_INDEXED_SECTIONS(LWR_SCENARIO_VISIT_EXTRA)
#undef LWR_SCENARIO_VISIT_EXTRA
  }
};

}  // namespace lwr
