// Seeded random feasible scenes (experiments/sim/scene_generator.h).
#include "experiments/sim/scene_generator.h"

#include <atomic>
#include <random>
#include <thread>

#include "experiments/scenario/option_error.h"
#include "experiments/sim/inverse_kinematics.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/simulator.h"
#include "experiments/sim/start_checks.h"
#include "model/rigid_body_model.h"

namespace lwr {

namespace {

// One attempt's draws, always all of them and in this order, so that
// attempt a of scene i is the same whatever became of the earlier ones.
struct Draw {
  Vec3 start;
  double yaw, elbow, fraction, distance, lift;
};

Draw drawAttempt(std::mt19937_64& gen, const SceneGeneratorConfig& c) {
  // Our own uniform map: std::uniform_real_distribution differs between libraries.
  auto u = [&gen](double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(gen() >> 11) * 0x1.0p-53); };
  Draw d;
  for (int i = 0; i < 3; ++i) d.start[i] = u(c.start_min[i], c.start_max[i]);
  d.yaw = u(c.yaw_min_rad, c.yaw_max_rad);
  d.elbow = u(c.elbow_seed_min_rad, c.elbow_seed_max_rad);
  d.fraction = u(c.time_fraction_min, c.time_fraction_max);
  d.distance = u(c.distance_min_m, c.distance_max_m);
  d.lift = u(c.lift_min_m, c.lift_max_m);
  return d;
}

struct Attempt {
  bool ok = false;
  SceneRejection reason = SceneRejection::Ik;
};

Attempt reject(SceneRejection r) { return {false, r}; }

// The start pose of a draw: IK of the flange at the start point, tool down
// turned by the yaw; seeded as lwr-scene-search --poses (elbow up, joint 7
// against the yaw).
Attempt startPose(const Model& model, const LwrParameters& plant, const SceneGeneratorConfig& c, const Draw& d,
                  Vec7& q) {
  Mat3 down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const Mat3 R = Eigen::AngleAxisd(d.yaw, Vec3::UnitZ()).toRotationMatrix() * down;
  Vec7 seed;
  seed << -0.3, -0.4, d.elbow, 1.6, 0.0, -0.9, -d.yaw;
  const IkResult ik = solveFlangePose(model, d.start, R, seed, 500, 1e-9);
  // The line starts at FK(q0) anyway: a millimetre off the drawn point is fine.
  if (ik.position_error_m > 1e-3 || ik.orientation_error_rad > 1e-2) return reject(SceneRejection::Ik);
  const Vec7 m = Vec7::Constant(c.joint_margin_rad);
  if ((ik.q.array() < (plant.q_min_rad + m).array()).any() || (ik.q.array() > (plant.q_max_rad - m).array()).any())
    return reject(SceneRejection::JointMargin);
  q = ik.q;
  return {true, SceneRejection::Ik};
}

// The rest of an attempt: start checks, the free run, the placement.
Attempt tryScene(const Scenario& base, const LwrParameters& plant, const LwrParameters& controller,
                 const SceneGeneratorConfig& c, const Draw& d, const Vec7& q0, GeneratedScene& out) {
  Scenario sc = base;
  sc.trajectory.q_initial = q0;
  if (!std::isnan(c.length_m)) sc.trajectory.length = c.length_m;
  if (!std::isnan(c.duration_s)) sc.trajectory.duration = c.duration_s;
  const Scenario free = obstacleFreeScenario(sc);
  try {
    checkStart(free, plant, controller);
  } catch (const InputError&) {
    return reject(SceneRejection::StartChecks);
  }
  const RunResult run = simulateRun(free, plant, controller);
  if (!run.status.ok()) return reject(SceneRejection::FreeRunFailed);
  for (const Vec3& e : run.e_pos)
    if (e.norm() > c.max_path_error_m) return reject(SceneRejection::PathError);
  const double ratio = maxJointRangeRatio(run, plant);
  if (ratio > c.max_range_ratio) return reject(SceneRejection::JointRange);
  SceneTarget t;
  t.link = c.link;
  t.time_fraction = d.fraction;
  t.distance_m = d.distance;
  t.lift_m = d.lift;
  try {
    const Placement p = placeObstacle(sc, plant, run, t);
    Scenario placed = placedScenario(sc, p);
    checkStart(placed, plant, controller);  // check 2 with the sphere; 1 and 3 as above
    out.scenario = placed;
    out.target = t;
    out.placement = p;
    out.range_ratio = ratio;
  } catch (const InputError&) {
    return reject(SceneRejection::Placement);
  }
  return {true, SceneRejection::Ik};
}

}  // namespace

const char* sceneRejectionName(SceneRejection r) {
  static const char* const names[kNumSceneRejections] = {"ik",         "joint_margin", "start_checks", "free_run_failed",
                                                         "path_error", "joint_range",  "placement"};
  return names[static_cast<int>(r)];
}

GeneratedScene generateScene(const Scenario& base, const LwrParameters& plant, const LwrParameters& controller,
                             const SceneGeneratorConfig& cfg, std::size_t index) {
  const Model model = buildModel(plant);
  std::seed_seq seq{cfg.seed, static_cast<std::uint32_t>(index)};
  std::mt19937_64 gen(seq);
  GeneratedScene out;
  out.index = index;
  out.scenario = base;
  while (out.attempts < cfg.max_attempts) {
    ++out.attempts;
    const Draw d = drawAttempt(gen, cfg);
    Vec7 q0;
    Attempt a = startPose(model, plant, cfg, d, q0);
    if (a.ok) a = tryScene(base, plant, controller, cfg, d, q0, out);
    if (a.ok) {
      out.ok = true;
      out.scenario.name = "scene_" + std::to_string(index);
      return out;
    }
    ++out.rejected[static_cast<int>(a.reason)];
  }
  return out;
}

SceneSet generateScenes(const Scenario& base, const SceneGeneratorConfig& cfg, std::size_t first, std::size_t count,
                        int threads) {
  if (threads < 1) throw OptionError("--threads: " + std::to_string(threads) + " is out of range; allowed: >= 1");
  const LwrParameters plant = loadScenarioModel(base), controller = loadControllerModel(base);
  SceneSet set;
  set.scenes.resize(count);
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t i = next++; i < count; i = next++)
      set.scenes[i] = generateScene(base, plant, controller, cfg, first + i);
  };
  std::vector<std::thread> helpers;
  for (int k = 1; k < threads; ++k) helpers.emplace_back(work);
  work();
  for (std::thread& h : helpers) h.join();
  for (const GeneratedScene& s : set.scenes) {
    for (int r = 0; r < kNumSceneRejections; ++r) set.rejected[r] += s.rejected[r];
    set.attempts += s.attempts;
    set.accepted += s.ok ? 1 : 0;
  }
  return set;
}

}  // namespace lwr
