#pragma once
// The start checks of trajectory.type waypoints and joint (docs/design.md
// sec. 12, check 3 for paths other than the line), called by
// experiments/sim/start_checks.h with the same messages as the line's:
//  - waypoints: the IK walk (experiments/sim/path_reach.h) through the
//    reference poses, sampled at most 1 cm and 1° apart along each segment;
//    a pose out of reach names the waypoint that ends its segment
//    (`waypoint.3.position`), the start `trajectory.start_offset`, a pose
//    reachable only on another branch `trajectory.q_initial`;
//  - joint: trajectory.q_final inside the joint limits, and the quintic's
//    peak speed (15/8) |Δq_j| / T within every joint's speed limit
//    (trajectory.duration); the move between two configurations inside the
//    limits stays inside them (each q_j(t) is monotone between its ends);
//  - both: every reference orientation within |φ2| <= 70° of the ZYX task
//    angles relative to R_0 (the controller's Euler singularity at 90°,
//    experiments/sim/reference_path.h).
#include <string>

#include "experiments/scenario/scenario.h"
#include "experiments/sim/path_reach.h"
#include "model/lwr_parameters.h"

namespace lwr {

// The walk along the path of a type other than line, from the flange pose at
// q_initial of the controller's model (`start`); for joint, reachable.
PathReach pathReachOther(const Scenario& sc, const LwrParameters& plant, const Pose& start);

// Throws OptionError for a path of a type other than line that the verdict
// `r` or the checks above refuse.
void checkOtherPath(const Scenario& sc, const PathReach& r, const LwrParameters& plant, const LwrParameters& controller);

// The options of the path besides the line's, as text (StartChecker's memo key).
std::string otherPathKey(const Scenario& sc);

}  // namespace lwr
