#pragma once
// Start checks (docs/design.md sec. 12): what would make a run one that no
// real arm could make, found before anything is simulated and refused as bad
// input (OptionError, exit 2), naming the option:
//  0. the work the run asks for within its limits unless checks.allow_long
//     (checkWorkEstimate, experiments/scenario/options.h);
//  1. trajectory.q_initial inside the plant's joint limits (limits included):
//     the joint 1..7, its value and the limit;
//  2. no link capsule overlapping the obstacle at q_initial (obstacle.center:
//     the links and how deep), unless checks.allow_start_in_contact;
//  3. the reference line reachable: damped least-squares IK of the plant's
//     flange pose (position and the constant orientation R_0) at samples
//     1 cm apart along the line, each warm-started from the previous one,
//     joints kept inside their limits; every sample must be reached within
//     1 mm and 1 deg (the tolerances of task_completed). A sample that is not
//     is searched for on the other branches (IK from 200 deterministic seeds
//     inside the limits): found, the start is refused all the same
//     (trajectory.q_initial: the controller cannot jump branches, so it would
//     leave the limits or the line there); not found, the line is refused,
//     classified by the walk's IK without the limits: reachable only past a
//     limit (which joint, the value it needs) or not at all.
// They need the model (kinematics, limits, capsules), so they are not part of
// validateScenario. What the controller does along the way (the null-space
// drift of the redundant joints) cannot be foreseen here: that stays a
// warning of the run (analysis/run_warnings.h).
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "experiments/scenario/scenario.h"
#include "experiments/sim/path_reach.h"
#include "model/lwr_parameters.h"

namespace lwr {

// A link overlapping the obstacle at q_initial.
struct StartContact {
  int link = 0;          // 1..7
  double depth_m = 0.0;  // penetration δ = −gap > 0
  int obstacle = 1;      // 1..4
};
// Every link in contact with an enabled obstacle (where its motion has it
// at t = 0) at q_initial, obstacle by obstacle (empty without obstacles).
std::vector<StartContact> startContacts(const Scenario& sc, const LwrParameters& plant);

// IK along the line of sc.trajectory as the simulator builds it: the start is
// the controller model's flange at q_initial plus start_offset, R_0 its
// orientation; the poses are reached by the plant's kinematics and limits.
PathReach pathReach(const Scenario& sc, const LwrParameters& plant, const LwrParameters& controller);

// Check 1 and check 2 alone (OptionError naming trajectory.q_initial, resp.
// obstacle.center).
void checkInitialConfiguration(const Scenario& sc, const LwrParameters& plant);
void checkStartContact(const Scenario& sc, const LwrParameters& plant);

// Checks 0-3 in that order; throws OptionError at the first that fails
// (also for a line whose poses are all reachable inside the limits, but only
// on another branch than the one the controller follows from q_initial,
// PathReach::s_branch_m).
void checkStart(const Scenario& sc, const LwrParameters& plant, const LwrParameters& controller);

// checkStart for many scenarios (the cases of a grid): the models are loaded
// once per model file, and the verdict of the path check (the expensive one,
// ~1-3 ms) is kept per distinct line (model files, q_initial, direction,
// start_offset, length), so a grid that varies other options, the obstacle
// included, pays it once; checks 1 and 2 take microseconds and run per case.
class StartChecker {
 public:
  void check(const Scenario& sc);  // throws what checkStart throws

 private:
  const std::vector<LwrParameters>& models(const Scenario& sc);  // {plant, controller}
  static constexpr std::size_t kMaxVerdicts = 4096;
  std::map<std::string, std::string> verdicts_;  // line -> "" (ok) or the path check's message (at most kMaxVerdicts)
  std::map<std::string, std::vector<LwrParameters>> models_;  // key -> {plant, controller}
};

}  // namespace lwr
