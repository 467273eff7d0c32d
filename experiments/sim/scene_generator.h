#pragma once
// Seeded random feasible scenes (docs/simulation.md, "Scene"): a start pose
// from IK of a random flange start point and tool orientation (tool down,
// turned about the vertical by a random yaw), inside the joint limits with a
// margin; the base scenario's line (the paper's length, time and direction
// unless changed); the obstacle placed on the forearm's path at a random
// time and distance (experiments/sim/scene_placement.h). A scene is kept
// when it passes the start checks (experiments/sim/start_checks.h) and its
// obstacle-free run stays within 95 % of every joint's range and within 1 cm
// of the line; otherwise the attempt is counted by its reason and a new one
// is drawn. Scene i draws from its own generator, seeded by (seed, i) like
// lwr-batch's cases (docs/design.md sec. 4): the scenes are the same at any
// thread count and for any subset of indices.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/scenario/scenario.h"
#include "experiments/sim/scene_placement.h"
#include "model/lwr_parameters.h"

namespace lwr {

struct SceneGeneratorConfig {
  std::uint32_t seed = 1;
  // The flange's start point: uniform in this box (world frame, m).
  Vec3 start_min = Vec3(0.45, -0.50, 0.25), start_max = Vec3(0.65, -0.40, 0.45);
  double yaw_min_rad = -M_PI, yaw_max_rad = M_PI;      // tool down, turned about the vertical
  double elbow_seed_min_rad = -0.8, elbow_seed_max_rad = 0.8;  // the IK seed's joint 3 (picks the elbow swing)
  double joint_margin_rad = 0.1;                       // the start inside [q_min + m, q_max − m]
  double length_m = NAN, duration_s = NAN;             // NaN: the base scenario's (the paper's 0.89 m, 0.9 s)
  int link = 4;                                        // the link the obstacle is placed on (the forearm)
  double time_fraction_min = 0.2, time_fraction_max = 0.6;  // of the motion
  double distance_min_m = 0.04, distance_max_m = 0.18;      // from the link's proximal joint
  double lift_min_m = 0.0, lift_max_m = 0.05;
  double max_range_ratio = 0.95;                       // |q − mid| / half-range in the free run
  double max_path_error_m = 0.01;                      // the free run's distance from the line
  int max_attempts = 200;                              // per scene
};

// Why an attempt was rejected, in table order.
enum class SceneRejection { Ik, JointMargin, StartChecks, FreeRunFailed, PathError, JointRange, Placement };
constexpr int kNumSceneRejections = 7;
const char* sceneRejectionName(SceneRejection r);  // "ik", "joint_margin", ...
using SceneRejectionCounts = std::array<long, kNumSceneRejections>;

struct GeneratedScene {
  std::size_t index = 0;
  bool ok = false;         // false: max_attempts all rejected
  int attempts = 0;        // drawn for this scene, the accepted one included
  Scenario scenario;       // the base with q_initial, the line and obstacle.center set
  SceneTarget target;      // link, time_fraction, distance, lift
  Placement placement;
  double range_ratio = NAN;  // the free run's largest |q − mid| / half-range
  SceneRejectionCounts rejected{};
};

// Scene `index` of `cfg.seed` on top of `base` (plant and controller: its
// models, loadScenarioModel / loadControllerModel).
GeneratedScene generateScene(const Scenario& base, const LwrParameters& plant, const LwrParameters& controller,
                             const SceneGeneratorConfig& cfg, std::size_t index);

struct SceneSet {
  std::vector<GeneratedScene> scenes;  // index order, scenes[i].index == first + i
  SceneRejectionCounts rejected{};     // summed over the scenes
  long attempts = 0;                   // = accepted + sum of rejected
  long accepted = 0;
};

// Scenes first .. first + count − 1 on `threads` worker threads (>= 1).
SceneSet generateScenes(const Scenario& base, const SceneGeneratorConfig& cfg, std::size_t first, std::size_t count,
                        int threads);

}  // namespace lwr
