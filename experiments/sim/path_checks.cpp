// The start checks of waypoint paths and joint moves (see path_checks.h).
#include "experiments/sim/path_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "experiments/scenario/option_error.h"
#include "experiments/sim/reference_path.h"
#include "model/kinematics.h"
#include "model/rigid_body_model.h"
#include "model/task_pose.h"

namespace lwr {
namespace {

constexpr double kAngleSpacing_rad = M_PI / 180.0;  // IK samples at most 1° apart in orientation
constexpr int kLengthSubsteps = 200;               // per segment, to measure a spline segment's length
constexpr double kDeg = 180.0 / M_PI;

std::string text(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

std::string waypointOption(int i, const char* field) {  // i 1-based
  return (i == 1 ? std::string("waypoint.") : "waypoint." + std::to_string(i) + ".") + field;
}

WaypointPath scenarioPath(const Scenario& sc, const Pose& start) {
  return WaypointPath(scenarioWaypoints(sc, start.p + sc.trajectory.start_offset, start.R),
                      scenarioTiming(sc.trajectory));
}

// The poses of the path, at most kSampleSpacing_m and kAngleSpacing_rad apart
// along each segment (its length measured on a fine grid: a spline segment is
// longer than its chord), every waypoint a sample.
std::vector<PoseTarget> pathTargets(const WaypointPath& path) {
  std::vector<PoseTarget> out;
  const std::vector<PathPoint>& w = path.points();
  auto add = [&](double t) {
    const PoseSample s = path.at(t);
    out.push_back({t, s.p_m, s.q.toRotationMatrix()});
  };
  add(0.0);
  for (std::size_t i = 1; i < w.size(); ++i) {
    const double t0 = w[i - 1].t_s, h = w[i].t_s - t0;
    double length = 0.0;
    Vec3 prev = path.at(t0).p_m;
    for (int k = 1; k <= kLengthSubsteps; ++k) {
      const Vec3 p = path.at(t0 + h * k / kLengthSubsteps).p_m;
      length += (p - prev).norm();
      prev = p;
    }
    const double angle = w[i].q.angularDistance(w[i - 1].q);
    const int n = std::max({1, static_cast<int>(std::ceil(length / kSampleSpacing_m)),
                            static_cast<int>(std::ceil(angle / kAngleSpacing_rad))});
    for (int k = 1; k <= n; ++k) add(k == n ? w[i].t_s : t0 + h * k / n);
  }
  return out;
}

// The waypoint (1-based) whose segment holds time t of the motion.
int segmentOf(const WaypointPath& path, double t) {
  const std::vector<PathPoint>& w = path.points();
  int i = 1;
  while (i + 1 < static_cast<int>(w.size()) && t > w[static_cast<std::size_t>(i)].t_s) ++i;
  return i;
}

std::string missReason(const PathReach& r, const LwrParameters& plant) {
  if (r.beyond_joint != 0) {
    const int j = r.beyond_joint - 1;
    return "is reachable only with joint " + std::to_string(r.beyond_joint) + " at " + text("%.4g", r.beyond_q_rad) +
           " rad, beyond its limits [" + text("%.6g, %.6g", plant.q_min_rad[j], plant.q_max_rad[j]) + "] rad";
  }
  return "cannot be reached: inside the joint limits IK misses it by " +
         text("%.1f mm and %.2f deg", 1e3 * r.position_error_m, kDeg * r.orientation_error_rad);
}

void checkWaypointReach(const Scenario& sc, const PathReach& r, const WaypointPath& path, const LwrParameters& plant) {
  const std::string allowed = "; allowed: every pose of the path reachable within 1 mm and 1 deg inside the joint "
                              "limits (IK along the path from trajectory.q_initial, docs/design.md sec. 12)";
  if (!r.reachable) {
    if (r.samples == 1) throw OptionError("trajectory.start_offset: the start of the path " + missReason(r, plant) + allowed);
    const int i = segmentOf(path, r.s_missed_m);
    throw OptionError(waypointOption(i, "position") + ": the path from " +
                      (i == 1 ? std::string("the start") : "waypoint " + std::to_string(i - 1)) + " to waypoint " +
                      std::to_string(i) + " leaves the reachable poses: its pose at t = " + text("%.3f", r.s_missed_m) +
                      " s of the motion " + missReason(r, plant) + allowed);
  }
  if (std::isnan(r.s_branch_m)) return;
  const std::string need = branchNeed(r, plant);
  (void)sc;
  throw OptionError("trajectory.q_initial: the path cannot be followed from it inside the joint limits: at t = " +
                    text("%.3f", r.s_branch_m) + " s of the motion " + need +
                    "; its poses are reachable only on another branch (a wrist flip, or a joint a full turn away), "
                    "which the controller cannot reach continuously; allowed: a start configuration from which IK "
                    "follows the whole path inside the limits (docs/design.md sec. 12)");
}

// |φ2| of R R_0ᵀ, the controller's task pitch (reference_path.h).
double taskPitch(const Mat3& R, const Mat3& R0) { return std::abs(eulerZYX(R * R0.transpose())[1]); }

[[noreturn]] void pitchError(const std::string& option, const std::string& where, double pitch) {
  throw OptionError(option + ": " + where + " turns the flange to a ZYX pitch of " + text("%.1f", kDeg * pitch) +
                    " deg from its start orientation; allowed: at most " + text("%.0f", kDeg * kMaxTaskPitch_rad) +
                    " deg (the controller's Euler angles are singular at 90 deg, docs/design.md sec. 6)");
}

void checkJointMove(const Scenario& sc, const LwrParameters& plant, const LwrParameters& controller) {
  const TrajectoryConfig& t = sc.trajectory;
  for (int j = 0; j < kNumJoints; ++j) {
    const double q = t.q_final[j], lo = plant.q_min_rad[j], hi = plant.q_max_rad[j];
    if (q > hi || q < lo)
      throw OptionError("trajectory.q_final: joint " + std::to_string(j + 1) + " at " + text("%.6g", q) +
                        " rad is beyond its " + (q > hi ? "upper limit " : "lower limit ") +
                        text("%.6g", q > hi ? hi : lo) + " rad; allowed: [" + text("%.6g, %.6g", lo, hi) +
                        "] rad for joint " + std::to_string(j + 1) + " (the model's position limits)");
  }
  const JointMove move(t.q_initial, t.q_final, t.duration);
  const Vec7 peak = move.peakSpeed();
  for (int j = 0; j < kNumJoints; ++j) {
    const double limit = plant.qd_max_rad_per_s[j];
    if (limit > 0.0 && peak[j] > limit)
      throw OptionError("trajectory.duration: the joint move reaches " + text("%.4g", peak[j]) + " rad/s on joint " +
                        std::to_string(j + 1) + " (15/8 |q_final - q_initial| / T), above its speed limit " +
                        text("%.4g", limit) + " rad/s; allowed: trajectory.duration >= " +
                        text("%.4g", peak[j] * t.duration / limit) + " s for this move");
  }
  const Model model = buildModel(controller);
  Data d;
  forwardKinematics(model, d, t.q_initial);
  const Mat3 R0 = flangePose(model, d).R;
  for (int k = 0; k <= 100; ++k) {
    forwardKinematics(model, d, move.at(t.duration * k / 100).q);
    const double pitch = taskPitch(flangePose(model, d).R, R0);
    if (pitch > kMaxTaskPitch_rad) pitchError("trajectory.q_final", "the joint move", pitch);
  }
}

}  // namespace

PathReach pathReachOther(const Scenario& sc, const LwrParameters& plant, const Pose& start) {
  if (sc.trajectory.type != "waypoints") return PathReach{};
  return walkPoses(pathTargets(scenarioPath(sc, start)), plant, sc.trajectory.q_initial);
}

void checkOtherPath(const Scenario& sc, const PathReach& r, const LwrParameters& plant, const LwrParameters& controller) {
  if (sc.trajectory.type == "joint") {
    checkJointMove(sc, plant, controller);
    return;
  }
  const Model model = buildModel(controller);
  Data d;
  forwardKinematics(model, d, sc.trajectory.q_initial);
  const Pose start = flangePose(model, d);
  const WaypointPath path = scenarioPath(sc, start);
  // The pitch along a slerp is not bounded by its ends' (the axis need not
  // be the pitch axis): sampled, and the segment's largest named.
  for (std::size_t i = 1; i < path.points().size(); ++i) {
    const double t0 = path.points()[i - 1].t_s, t1 = path.points()[i].t_s;
    double pitch = 0.0;
    for (int k = 1; k <= 50; ++k)
      pitch = std::max(pitch, taskPitch(path.at(t0 + (t1 - t0) * k / 50).q.toRotationMatrix(), start.R));
    const WaypointConfig& w = sc.waypointAt(static_cast<int>(i) - 1);
    if (pitch > kMaxTaskPitch_rad)
      pitchError(waypointOption(static_cast<int>(i), w.orientation == "quaternion" ? "quaternion" : "rpy"),
                 "the path to waypoint " + std::to_string(i), pitch);
  }
  checkWaypointReach(sc, r, path, plant);
}

std::string otherPathKey(const Scenario& sc) {
  const TrajectoryConfig& t = sc.trajectory;
  std::string k = t.type + '\n' + t.timing + '\n';
  auto add = [&](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) k += text("%.17g,", v[i]);
  };
  add(t.q_final);
  add(Vec3(t.duration, 0.0, 0.0));
  for (int i = 0; i < Scenario::kWaypoints; ++i) {
    const WaypointConfig& w = sc.waypointAt(i);
    k += (w.enabled ? "1" : "0") + w.frame + w.orientation + '\n';
    add(Vec3(w.time, 0.0, 0.0));
    add(w.position);
    add(w.rpy);
    add(w.quaternion);
  }
  return k;
}

}  // namespace lwr
