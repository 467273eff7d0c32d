// The classification of the collision pipeline in runs (docs/pipeline.md,
// "Classification"), the option that reacts to accidental collisions only,
// and the `retract` reaction:
//  - experiments/examples/intentional_push.ini (a soft sphere moving at 5 mm/s
//    into the standing arm, labelled intentional) is classified intentional on
//    every detected tick, the paper's impact (the default scene) accidental;
//  - strategy.react_to accidental: on the push, nullspace gives the torques of
//    strategy none bit for bit (its only difference is the reaction K_R0 r on
//    detection, eq. 24), mode tracking throughout; on the impact, the torques
//    of react_to all bit for bit;
//  - retract: the estimated contact point leaves the obstacle along the
//    estimated force, so the true contact point's velocity points out of the
//    obstacle (along the true force on the robot) while it retracts, and the
//    contact ends sooner than when the arm only brakes (stop).
#include <gtest/gtest.h>

#include <string>

#include "analysis/metrics.h"
#include "experiments/scenario/option_error.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"
#include "model/mode.h"

namespace lwr {
namespace {

Scenario pushScene() {
  return loadScenarioFile(std::string(LWR_SOURCE_DIR) + "/experiments/examples/intentional_push.ini");
}

struct ClassCount {
  int none = 0, accidental = 0, intentional = 0;
};
ClassCount countClasses(const RunResult& r) {
  ClassCount c;
  for (int v : r.contact_class) (v == 0 ? c.none : v == 1 ? c.accidental : c.intentional) += 1;
  return c;
}

double lastContactTime(const RunResult& r) {
  double t = NAN;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.contact_force_total[k].norm() > 0.0) t = r.t[k];
  return t;
}

TEST(ContactClasses, SlowPushIsIntentionalAndThePaperImpactAccidental) {
  const RunResult push = runScenario(pushScene());
  ASSERT_TRUE(push.status.ok()) << push.status.text();
  const ClassCount p = countClasses(push);
  EXPECT_GT(p.intentional, 100);
  EXPECT_EQ(p.accidental, 0);
  EXPECT_DOUBLE_EQ(metricValue(push.metrics, "classification_accuracy"), 1.0);
  // Isolation is not asked for here: the push stays within a few thresholds,
  // where the proximal tie rule reports link 2 (docs/pipeline.md, "Isolation").

  Scenario impact;  // the paper's scene, test 1
  const RunResult hit = runScenario(impact);
  ASSERT_TRUE(hit.status.ok()) << hit.status.text();
  const ClassCount h = countClasses(hit);
  EXPECT_GT(h.accidental, 20);
  EXPECT_EQ(h.intentional, 0);
  EXPECT_DOUBLE_EQ(metricValue(hit.metrics, "classification_accuracy"), 1.0);
}

TEST(ContactClasses, ReactingToAccidentalOnlyIgnoresThePushAndNotTheImpact) {
  Scenario push = pushScene();
  const RunResult reacting = runScenario(push);
  push.strategy.react_to = "accidental";
  const RunResult ignoring = runScenario(push);
  push.strategy.react_to = "all";
  push.strategy.kind = "none";
  const RunResult none = runScenario(push);
  ASSERT_TRUE(reacting.status.ok() && ignoring.status.ok() && none.status.ok());
  ASSERT_EQ(ignoring.tau.size(), none.tau.size());
  for (std::size_t k = 0; k < none.tau.size(); ++k) {
    ASSERT_EQ(ignoring.tau[k], none.tau[k]) << "tick " << k;
    ASSERT_EQ(ignoring.mode[k], static_cast<int>(Mode::Tracking)) << "tick " << k;
  }
  bool reacted = false;
  for (int m : reacting.mode) reacted = reacted || m == static_cast<int>(Mode::Reacting);
  EXPECT_TRUE(reacted);
  EXPECT_NE(reacting.tau.back(), none.tau.back());

  Scenario impact;
  const RunResult all = runScenario(impact);
  impact.strategy.react_to = "accidental";
  const RunResult accidental = runScenario(impact);
  ASSERT_EQ(all.tau.size(), accidental.tau.size());
  for (std::size_t k = 0; k < all.tau.size(); ++k) ASSERT_EQ(all.tau[k], accidental.tau[k]) << "tick " << k;
}

TEST(ContactClasses, RetractMovesTheContactPointOutOfTheObstacle) {
  Scenario sc;
  sc.strategy.kind = "retract";
  const RunResult retract = runScenario(sc);
  sc.strategy.kind = "stop";
  const RunResult stop = runScenario(sc);
  ASSERT_TRUE(retract.status.ok() && stop.status.ok());
  int retracting = 0, outward = 0;
  for (std::size_t k = 0; k < retract.t.size(); ++k) {
    if (retract.mode[k] != static_cast<int>(Mode::Reacting)) continue;
    const int link = retract.contact_link[k];
    if (link == 0) continue;
    ++retracting;
    const Vec3& F = retract.contact_force[k][static_cast<std::size_t>(link - 1)];
    // The obstacle's force on the robot points out of the obstacle; -penetration_rate is the outward speed.
    outward += retract.penetration_rate[k][link - 1] < 0.0 && F.norm() > 0.0;
  }
  ASSERT_GT(retracting, 5);
  EXPECT_GT(outward, retracting / 2);
  EXPECT_LT(lastContactTime(retract), lastContactTime(stop));
  bool stopped = false;
  for (int m : retract.mode) stopped = stopped || m == static_cast<int>(Mode::Stopped);
  EXPECT_TRUE(stopped);  // it brakes once the contact is over
}

TEST(ContactClasses, WhatReadsThePipelineNeedsItOn) {
  Scenario sc;
  sc.pipeline.enabled = false;
  sc.strategy.kind = "retract";
  EXPECT_THROW(validateScenario(sc), OptionError);
  sc.strategy.kind = "nullspace";
  sc.strategy.react_to = "accidental";
  EXPECT_THROW(validateScenario(sc), OptionError);
  sc.pipeline.enabled = true;
  EXPECT_NO_THROW(validateScenario(sc));
}

}  // namespace
}  // namespace lwr
