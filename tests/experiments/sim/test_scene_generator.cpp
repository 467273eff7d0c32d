// Seeded random feasible scenes (experiments/sim/scene_generator.h): they
// pass the start checks, their obstacle-free runs stay inside 95 % of the
// joint ranges (by the metric, an independent computation), they are the
// same from the same seed at any thread count, and the counts add up.
#include <gtest/gtest.h>

#include "analysis/metrics.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/scene_generator.h"
#include "experiments/sim/start_checks.h"

namespace {

constexpr std::size_t kScenes = 3;

const lwr::SceneSet& scenesOfSeed7() {
  static const lwr::SceneSet set = [] {
    lwr::SceneGeneratorConfig cfg;
    cfg.seed = 7;
    return lwr::generateScenes(lwr::Scenario{}, cfg, 0, kScenes, 2);
  }();
  return set;
}

bool sameScene(const lwr::GeneratedScene& a, const lwr::GeneratedScene& b) {
  return a.ok == b.ok && a.attempts == b.attempts && a.rejected == b.rejected &&
         a.scenario.trajectory.q_initial == b.scenario.trajectory.q_initial &&
         a.scenario.obstacle.center == b.scenario.obstacle.center && a.target.time_fraction == b.target.time_fraction &&
         a.target.distance_m == b.target.distance_m && a.target.lift_m == b.target.lift_m;
}

TEST(SceneGenerator, ScenesPassTheStartChecksAndStayInsideTheRanges) {
  const lwr::SceneSet& set = scenesOfSeed7();
  ASSERT_EQ(set.scenes.size(), kScenes);
  const lwr::Scenario base;
  const lwr::LwrParameters plant = lwr::loadScenarioModel(base);
  for (const lwr::GeneratedScene& g : set.scenes) {
    ASSERT_TRUE(g.ok) << "scene " << g.index;
    EXPECT_NO_THROW(lwr::checkStart(g.scenario, plant, plant)) << "scene " << g.index;
    const lwr::Vec7& q = g.scenario.trajectory.q_initial;
    EXPECT_TRUE(((q - plant.q_min_rad).array() >= 0.1).all() && ((plant.q_max_rad - q).array() >= 0.1).all());
    EXPECT_EQ(g.scenario.trajectory.length, base.trajectory.length);  // the paper's line by default
    EXPECT_EQ(g.scenario.trajectory.duration, base.trajectory.duration);
    EXPECT_TRUE(g.scenario.obstacle.enabled);
    EXPECT_EQ(g.target.link, 4);
    // The obstacle-free run's joint ratio by the metrics (analysis/metrics.cpp).
    const lwr::RunResult free = lwr::runScenario(lwr::obstacleFreeScenario(g.scenario));
    const double ratio = lwr::metricValue(free.metrics, "max_joint_position_ratio");
    EXPECT_LE(ratio, 0.95) << "scene " << g.index;
    EXPECT_NEAR(ratio, g.range_ratio, 1e-9) << "scene " << g.index;
    EXPECT_EQ(lwr::metricValue(free.metrics, "task_completed"), 1.0) << "scene " << g.index;
  }
}

TEST(SceneGenerator, CountsAddUp) {
  const lwr::SceneSet& set = scenesOfSeed7();
  long rejected = 0;
  for (const lwr::GeneratedScene& g : set.scenes) {
    long own = 0;
    for (long r : g.rejected) own += r;
    EXPECT_EQ(g.attempts, own + (g.ok ? 1 : 0)) << "scene " << g.index;
  }
  for (long r : set.rejected) rejected += r;
  EXPECT_EQ(set.attempts, set.accepted + rejected);
  EXPECT_EQ(set.accepted, static_cast<long>(kScenes));
  EXPECT_STREQ(lwr::sceneRejectionName(lwr::SceneRejection::JointRange), "joint_range");
}

TEST(SceneGenerator, ReproducibleFromTheSeedAtAnyThreadCount) {
  const lwr::SceneSet& two_threads = scenesOfSeed7();
  lwr::SceneGeneratorConfig cfg;
  cfg.seed = 7;
  const lwr::Scenario base;
  const lwr::LwrParameters plant = lwr::loadScenarioModel(base);
  // One thread, and scene 2 alone: the same scenes, bit for bit.
  const lwr::SceneSet one_thread = lwr::generateScenes(base, cfg, 1, kScenes - 1, 1);
  for (std::size_t i = 1; i < kScenes; ++i)
    EXPECT_TRUE(sameScene(one_thread.scenes[i - 1], two_threads.scenes[i])) << "scene " << i;
  EXPECT_TRUE(sameScene(lwr::generateScene(base, plant, plant, cfg, 2), two_threads.scenes[2]));
  // Another seed: other scenes.
  cfg.seed = 8;
  const lwr::GeneratedScene other = lwr::generateScene(base, plant, plant, cfg, 0);
  EXPECT_NE(other.scenario.trajectory.q_initial, two_threads.scenes[0].scenario.trajectory.q_initial);
  EXPECT_NE(other.scenario.obstacle.center, two_threads.scenes[0].scenario.obstacle.center);
}

}  // namespace
