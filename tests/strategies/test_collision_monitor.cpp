// Mode sequences of the collision monitor for scripted residuals, against the
// documented rules (design.md sec. 4): reacting while CD > 1, relaxed while
// r_CD > r_relax (hysteresis band optional), aborted latched.
#include <gtest/gtest.h>

#include <vector>

#include "strategies/collision_monitor.h"

namespace lwr {
namespace {

MonitorConfig paperThresholds(double relax, double abort, double band = 0.0) {
  MonitorConfig t;
  t.r_low << 2, 2, 1, 1, 1, 0.4, 0.4;
  t.r_relax = relax;
  t.r_abort = abort;
  t.relax_hysteresis = band;
  return t;
}

// r with |r_j| = value on joint j only.
Vec7 on(int j, double value) {
  Vec7 r = Vec7::Zero();
  r[j] = value;
  return r;
}

std::vector<Mode> run(CollisionMonitor& m, const std::vector<Vec7>& signal, std::vector<RunEvent>* events) {
  std::vector<Mode> modes;
  for (std::size_t k = 0; k < signal.size(); ++k) modes.push_back(m.update(1e-3 * k, signal[k], events));
  return modes;
}

TEST(CollisionMonitor, DetectionIsPerJointRelativeToItsThreshold) {
  CollisionMonitor m(paperThresholds(0, 0));
  // 1.5 N·m is below r_low,1 = 2 but above r_low,4 = 1.
  EXPECT_EQ(m.update(0, on(0, 1.5)), Mode::Tracking);
  EXPECT_DOUBLE_EQ(m.CD(), 0.75);
  EXPECT_EQ(m.update(0, on(3, -1.5)), Mode::Reacting);  // |r| counts
  EXPECT_DOUBLE_EQ(m.CD(), 1.5);
  EXPECT_DOUBLE_EQ(m.rCD(), 1.5);
  EXPECT_EQ(m.update(0, on(6, 0.4)), Mode::Tracking);  // CD = 1 is not > 1
}

TEST(CollisionMonitor, UpAndDownThroughEveryThreshold) {
  CollisionMonitor m(paperThresholds(3, 4));
  std::vector<RunEvent> ev;
  const std::vector<Vec7> signal = {on(1, 0.5), on(1, 2.5), on(1, 3.5), on(1, 2.5), on(1, 0.5),
                                    on(1, 3.5), on(1, 4.5), on(1, 0.0), on(1, 2.5)};
  const std::vector<Mode> expected = {Mode::Tracking, Mode::Reacting, Mode::Relaxed, Mode::Reacting, Mode::Tracking,
                                      Mode::Relaxed,  Mode::Aborted,  Mode::Aborted, Mode::Aborted};
  EXPECT_EQ(run(m, signal, &ev), expected);
  // One event per change: reacting, relaxed, reacting, tracking, relaxed, aborted.
  ASSERT_EQ(ev.size(), 6u);
  EXPECT_EQ(ev[0].kind, "mode_reacting");
  EXPECT_EQ(ev[0].index, 2);  // joint 2, 1-based
  EXPECT_DOUBLE_EQ(ev[0].value, 2.5);
  EXPECT_DOUBLE_EQ(ev[1].t_s, 2e-3);
  EXPECT_EQ(ev[5].kind, "mode_aborted");
  EXPECT_DOUBLE_EQ(ev[5].value, 4.5);
}

TEST(CollisionMonitor, RelaxHysteresisBand) {
  CollisionMonitor m(paperThresholds(3, 0, 0.5));
  const std::vector<Vec7> signal = {on(2, 3.2), on(2, 2.8), on(2, 2.6), on(2, 2.4), on(2, 2.8)};
  // Relaxed above 3; stays relaxed down to 2.5; then only reacting, and 2.8 < 3 does not re-enter.
  const std::vector<Mode> expected = {Mode::Relaxed, Mode::Relaxed, Mode::Relaxed, Mode::Reacting, Mode::Reacting};
  EXPECT_EQ(run(m, signal, nullptr), expected);
}

TEST(CollisionMonitor, WithoutThresholdsOnlyReacting) {
  CollisionMonitor m(paperThresholds(0, 0));
  EXPECT_EQ(m.update(0, on(0, 100.0)), Mode::Reacting);
  EXPECT_TRUE(m.detected());
}

TEST(CollisionMonitor, RejectsThresholdsOutOfOrder) {
  EXPECT_THROW(CollisionMonitor(paperThresholds(1.5, 0)), std::invalid_argument);  // r_relax <= max r_low
  EXPECT_THROW(CollisionMonitor(paperThresholds(3, 2.5)), std::invalid_argument);  // r_abort < r_relax
  EXPECT_THROW(CollisionMonitor(paperThresholds(0, 1.0)), std::invalid_argument);  // r_abort <= max r_low
  EXPECT_THROW(CollisionMonitor(paperThresholds(3, 4, -1)), std::invalid_argument);
  MonitorConfig t = paperThresholds(0, 0);
  t.r_low[3] = 0.0;
  EXPECT_THROW(CollisionMonitor{t}, std::invalid_argument);
}

// The monitor section's defaults are the table's (docs/options.md): the
// paper's thresholds, 1 % of the torque limits; r_low_scale scales them.
TEST(CollisionMonitor, DefaultsAreThePapersAndTheScaleApplies) {
  const MonitorConfig defaults;
  EXPECT_EQ(defaults.r_low, paperThresholds(0, 0).r_low);
  EXPECT_EQ(defaults.r_relax, 0.0);
  EXPECT_EQ(defaults.r_abort, 0.0);
  MonitorConfig scaled = defaults;
  scaled.r_low_scale = 2.0;
  EXPECT_EQ(detectionThresholds(scaled), 2.0 * defaults.r_low);
  CollisionMonitor m(scaled);
  EXPECT_EQ(m.update(0, on(3, 1.5)), Mode::Tracking);  // below 2 x r_low,4 = 2
  EXPECT_DOUBLE_EQ(m.CD(), 0.75);
}

}  // namespace
}  // namespace lwr
