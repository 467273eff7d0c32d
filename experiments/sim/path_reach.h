#pragma once
// The IK walk of the start checks (docs/design.md sec. 12, check 3): damped
// least-squares IK of the plant's flange pose at each target in turn, each
// warm-started from the previous one, joints kept inside their limits by an
// active set and pulled away from them in the task's null space; a target
// missed is searched for on the other branches (200 deterministic seeds).
// experiments/sim/start_checks.h builds the targets of the line and turns
// the verdict into its messages; experiments/sim/path_checks.h those of the
// other paths.
#include <limits>
#include <string>
#include <vector>

#include "model/lwr_parameters.h"

namespace lwr {

inline constexpr double kSampleSpacing_m = 0.01;  // IK samples along a path

// One pose the flange must reach; `at` labels it in the verdict (the arc
// length of the line, m, or the time from the start of the motion, s).
struct PoseTarget {
  double at = 0.0;
  Vec3 p = Vec3::Zero();
  Mat3 R = Mat3::Identity();
};

struct PathReach {
  bool reachable = true;
  int samples = 0;             // targets checked (up to the first miss)
  double s_reached_m = 0.0;    // `at` of the last target reached
  double s_missed_m = 0.0;     // `at` of the first target missed (when !reachable)
  double position_error_m = 0.0;     // the limit-respecting IK's error there
  double orientation_error_rad = 0.0;
  int beyond_joint = 0;        // 1..7: without the limits the sample is reached with this joint beyond its limit
  double beyond_q_rad = 0.0;   // that joint's value then
  // The first sample that the walk along the line misses but another branch
  // reaches inside the limits (a wrist flip, a joint turned by 2π): every
  // pose is reachable, but not by following the line from q_initial.
  double s_branch_m = std::numeric_limits<double>::quiet_NaN();
  int branch_joint = 0;        // 1..7: the joint the walk would need beyond its limit there (0: none found)
  double branch_q_rad = 0.0;
};
// The walk from q_initial through the targets (the plant's kinematics and limits).
PathReach walkPoses(const std::vector<PoseTarget>& targets, const LwrParameters& plant, const Vec7& q_initial);
// What the walk would need where it leaves the limits (r.s_branch_m):
// "joint j would need q rad, beyond its limits [lo, hi] rad", or "inside the
// joint limits" when no single joint is to blame; the core of the start
// checks' branch messages for the line and for the other paths.
std::string branchNeed(const PathReach& r, const LwrParameters& plant);

}  // namespace lwr
