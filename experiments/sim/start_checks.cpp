#include "experiments/sim/start_checks.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "contact/obstacle_motion.h"
#include "contact/obstacle_shapes.h"
#include "contact/sphere_capsule.h"
#include "experiments/scenario/option_error.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/path_checks.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/trajectory.h"
#include "model/jacobian.h"
#include "model/kinematics.h"

namespace lwr {
namespace {

constexpr double kDeg = 180.0 / M_PI;

std::string text(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// A line whose poses are all reachable, but not continuously from
// q_initial inside the limits: the controller follows the branch it starts
// on, so the run would drive a joint past its limit (into its end stop).
// Refused like an unreachable line (docs/design.md sec. 12).
void checkBranch(const PathReach& r, const LwrParameters& plant) {
  if (std::isnan(r.s_branch_m)) return;
  const std::string need = branchNeed(r, plant);
  throw OptionError("trajectory.q_initial: the line cannot be followed from it inside the joint limits: at s = " +
                    text("%.3f", r.s_branch_m) + " m " + need +
                    "; its poses are reachable only on another branch (a wrist flip, or a joint a full turn away), "
                    "which the controller cannot reach continuously; allowed: a start configuration from which IK "
                    "follows the whole line inside the limits (docs/design.md sec. 12)");
}

void checkPath(const Scenario& sc, const LwrParameters& plant, const LwrParameters& controller) {
  const PathReach r = pathReach(sc, plant, controller);
  if (sc.trajectory.type != "line") {
    checkOtherPath(sc, r, plant, controller);
    return;
  }
  if (r.reachable) {
    checkBranch(r, plant);
    return;
  }
  const TrajectoryConfig& t = sc.trajectory;
  const bool at_start = r.samples == 1;
  std::string why;
  if (r.beyond_joint != 0) {
    const int j = r.beyond_joint - 1;
    why = "is reachable only with joint " + std::to_string(r.beyond_joint) + " at " + text("%.4g", r.beyond_q_rad) +
          " rad, beyond its limits [" + text("%.6g, %.6g", plant.q_min_rad[j], plant.q_max_rad[j]) + "] rad";
  } else {
    why = "cannot be reached: inside the joint limits IK misses it by " +
          text("%.1f mm and %.2f deg", 1e3 * r.position_error_m, kDeg * r.orientation_error_rad);
  }
  const std::string allowed = "; allowed: every pose of the line reachable within 1 mm and 1 deg inside the joint "
                              "limits (IK along the line from trajectory.q_initial, docs/design.md sec. 12)";
  if (at_start)
    throw OptionError("trajectory.start_offset: the start of the line " + why + allowed);
  throw OptionError("trajectory.length: the line of " + text("%.4g", t.length) + " m along trajectory.direction (" +
                    text("%.3g, %.3g, %.3g", t.direction.x(), t.direction.y(), t.direction.z()) +
                    ") leaves the reachable poses: its pose at s = " + text("%.3f", r.s_missed_m) + " m " + why +
                    allowed + " (here trajectory.length <= " + text("%.3f", r.s_reached_m) + " m)");
}

// The options the path check reads, as text: the memo key of StartChecker.
std::string pathKey(const Scenario& sc) {
  std::string k = sc.model.robot + '\n' + sc.model.file + '\n' + sc.model.controller_file + '\n' + sc.model.controller_dynamics + '\n';
  auto add = [&](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) k += text("%.17g,", v[i]);
  };
  const TrajectoryConfig& t = sc.trajectory;
  add(t.q_initial);
  add(t.direction);
  add(t.start_offset);
  add(Vec3(t.length, 0.0, 0.0));
  return k + otherPathKey(sc);
}

}  // namespace

void checkInitialConfiguration(const Scenario& sc, const LwrParameters& plant) {
  const Vec7& q = sc.trajectory.q_initial;
  for (int j = 0; j < kNumJoints; ++j) {
    const bool above = q[j] > plant.q_max_rad[j], below = q[j] < plant.q_min_rad[j];
    if (!above && !below) continue;
    throw OptionError("trajectory.q_initial: joint " + std::to_string(j + 1) + " at " + text("%.6g", q[j]) +
                      " rad is beyond its " + (above ? "upper limit " : "lower limit ") +
                      text("%.6g", above ? plant.q_max_rad[j] : plant.q_min_rad[j]) + " rad; allowed: [" +
                      text("%.6g, %.6g", plant.q_min_rad[j], plant.q_max_rad[j]) + "] rad for joint " +
                      std::to_string(j + 1) + " (the model's position limits)");
  }
}

void checkStartContact(const Scenario& sc, const LwrParameters& plant) {
  if (sc.checks.allow_start_in_contact) return;
  const std::vector<StartContact> contacts = startContacts(sc, plant);
  if (contacts.empty()) return;
  std::string links;
  const int first = contacts.front().obstacle;
  for (const StartContact& c : contacts)
    if (c.obstacle == first)
      links += (links.empty() ? "link " : " and link ") + std::to_string(c.link) + " by " +
               text("%.1f", 1e3 * c.depth_m) + " mm";
  const ObstacleConfig& o = sc.obstacleAt(first - 1);
  const Vec3& c = o.center;
  const std::string section = first == 1 ? "obstacle" : "obstacle." + std::to_string(first);
  const std::string what = o.shape == "sphere" ? "the sphere (radius " + text("%.4g", o.radius) + " m at "
                                               : "the " + o.shape + " (at ";
  throw OptionError(section + ".center: " + what + text("%.4g, %.4g, %.4g", c.x(), c.y(), c.z()) + " m) overlaps " + links +
                    " at t = 0 (the start configuration trajectory.q_initial); allowed: no link in contact at the "
                    "start, or checks.allow_start_in_contact = true (--allow-start-in-contact) for a pre-loaded "
                    "contact");
}

std::vector<StartContact> startContacts(const Scenario& sc, const LwrParameters& plant) {
  std::vector<StartContact> out;
  const Model model = buildModel(plant);
  Data d;
  forwardKinematics(model, d, sc.trajectory.q_initial);
  for (int i = 0; i < Scenario::kObstacles; ++i) {
    const ObstacleConfig& o = sc.obstacleAt(i);
    if (!o.enabled) continue;
    const ObstacleShape shape = makeShape(o, ObstacleMotion(o).at(0.0).offset_m);
    for (int j = 0; j < kNumJoints; ++j) {
      const Pose X = linkPose(model, d, j);
      const CollisionCapsule& cap = plant.capsules[static_cast<std::size_t>(j)];
      const double gap = shapeCapsuleGeometry(shape, X.p + X.R * cap.p0_m, X.p + X.R * cap.p1_m, cap.radius_m).gap_m;
      if (gap < 0.0) out.push_back({j + 1, -gap, i + 1});
    }
  }
  return out;
}

PathReach pathReach(const Scenario& sc, const LwrParameters& plant, const LwrParameters& controller) {
  const TrajectoryConfig& t = sc.trajectory;
  const Model cmodel = buildModel(controller);
  Data d;
  forwardKinematics(cmodel, d, t.q_initial);
  const Pose start = flangePose(cmodel, d);
  if (t.type != "line") return pathReachOther(sc, plant, start);
  const Vec3 p0 = start.p + t.start_offset, u = t.direction.normalized();
  const int n = std::max(1, static_cast<int>(std::ceil(t.length / kSampleSpacing_m)));
  std::vector<PoseTarget> targets;
  for (int i = 0; i <= n; ++i) {
    const double s = t.length * i / n;
    targets.push_back({s, p0 + s * u, start.R});
  }
  return walkPoses(targets, plant, t.q_initial);
}

void checkStart(const Scenario& sc, const LwrParameters& plant, const LwrParameters& controller) {
  checkWorkEstimate(sc);
  checkInitialConfiguration(sc, plant);
  checkStartContact(sc, plant);
  checkPath(sc, plant, controller);
}

const std::vector<LwrParameters>& StartChecker::models(const Scenario& sc) {
  const std::string key = sc.model.robot + '\n' + sc.model.file + '\n' + sc.model.controller_file + '\n' + sc.model.controller_dynamics;
  auto it = models_.find(key);
  if (it == models_.end())
    it = models_.emplace(key, std::vector<LwrParameters>{loadScenarioModel(sc), loadControllerModel(sc)}).first;
  return it->second;
}

void StartChecker::check(const Scenario& sc) {
  checkWorkEstimate(sc);
  const std::vector<LwrParameters>& m = models(sc);
  checkInitialConfiguration(sc, m[0]);  // cheap: every case
  checkStartContact(sc, m[0]);
  const std::string key = pathKey(sc);
  auto it = verdicts_.find(key);
  if (it == verdicts_.end()) {
    // Bounded, so that a grid of 10^7 distinct lines does not keep 10^7
    // verdicts: the cases of one line are neighbours or recur periodically
    // in the product order, and a verdict computed again is the same.
    if (verdicts_.size() >= kMaxVerdicts) verdicts_.clear();
    std::string verdict;
    try {
      checkPath(sc, m[0], m[1]);
    } catch (const OptionError& e) {
      verdict = e.what();
    }
    it = verdicts_.emplace(key, verdict).first;
  }
  if (!it->second.empty()) throw OptionError(it->second);
}

}  // namespace lwr
