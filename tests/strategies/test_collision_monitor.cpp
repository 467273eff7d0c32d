// Mode sequences of the collision monitor for scripted residuals, against the
// documented rules (docs/design.md sec. 5): reacting while CD > 1, relaxed while
// r_CD > r_relax (hysteresis band optional), aborted latched.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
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

std::vector<Mode> run(CollisionMonitor& m, const std::vector<Vec7>& signal, std::vector<ModeChange>* changes) {
  std::vector<Mode> modes;
  for (std::size_t k = 0; k < signal.size(); ++k) {
    modes.push_back(m.update(1e-3 * k, signal[k]));
    if (changes && m.lastChange()) changes->push_back(*m.lastChange());
  }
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
  std::vector<ModeChange> ev;
  const std::vector<Vec7> signal = {on(1, 0.5), on(1, 2.5), on(1, 3.5), on(1, 2.5), on(1, 0.5),
                                    on(1, 3.5), on(1, 4.5), on(1, 0.0), on(1, 2.5)};
  const std::vector<Mode> expected = {Mode::Tracking, Mode::Reacting, Mode::Relaxed, Mode::Reacting, Mode::Tracking,
                                      Mode::Relaxed,  Mode::Aborted,  Mode::Aborted, Mode::Aborted};
  EXPECT_EQ(run(m, signal, &ev), expected);
  // One event per change: reacting, relaxed, reacting, tracking, relaxed, aborted.
  ASSERT_EQ(ev.size(), 6u);
  EXPECT_EQ(ev[0].mode, Mode::Reacting);
  EXPECT_STREQ(modeName(ev[0].mode), "reacting");
  EXPECT_EQ(ev[0].joint, 2);  // joint 2, 1-based
  EXPECT_DOUBLE_EQ(ev[0].value, 2.5);
  EXPECT_DOUBLE_EQ(ev[1].t_s, 2e-3);
  EXPECT_EQ(ev[5].mode, Mode::Aborted);
  EXPECT_DOUBLE_EQ(ev[5].value, 4.5);
}

TEST(CollisionMonitor, RelaxHysteresisBand) {
  CollisionMonitor m(paperThresholds(3, 0, 0.5));
  const std::vector<Vec7> signal = {on(2, 3.2), on(2, 2.8), on(2, 2.6), on(2, 2.4), on(2, 2.8)};
  // Relaxed above 3; stays relaxed down to 2.5; then only reacting, and 2.8 < 3 does not re-enter.
  const std::vector<Mode> expected = {Mode::Relaxed, Mode::Relaxed, Mode::Relaxed, Mode::Reacting, Mode::Reacting};
  EXPECT_EQ(run(m, signal, nullptr), expected);
}

TEST(CollisionMonitor, LastChangeOnlyOnTheTickThatChanged) {
  CollisionMonitor m(paperThresholds(0, 0));
  m.update(0.0, on(0, 3.0));
  ASSERT_TRUE(m.lastChange().has_value());
  m.update(1e-3, on(0, 3.0));
  EXPECT_FALSE(m.lastChange().has_value());
}

TEST(Mode, NamesAreTheFileContract) {
  EXPECT_EQ(kModeNames.size(), 5u);
  EXPECT_STREQ(modeName(Mode::Tracking), "tracking");
  EXPECT_STREQ(modeName(Mode::Relaxed), "relaxed");
  EXPECT_STREQ(modeName(Mode::Stopped), "stopped");
  EXPECT_EQ(static_cast<int>(Mode::Aborted), 3);
  EXPECT_STREQ(modeName(static_cast<Mode>(9)), "?");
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

// The rules at equality (docs/design.md sec. 5), after the
// paper's r_relax < r_CD <= r_abort for the relaxed mode: every comparison is
// strict, so a residual exactly on a threshold stays below it. Checked on the
// threshold and one ulp either side.
double below(double x) { return std::nextafter(x, 0.0); }
double above(double x) { return std::nextafter(x, 1e300); }

TEST(CollisionMonitorAtEquality, DetectionNeedsCDAboveOne) {
  // Joint 4 has r_low = 1 N*m, so CD = |r_4| exactly.
  CollisionMonitor at(paperThresholds(0, 0));
  EXPECT_EQ(at.update(0, on(3, 1.0)), Mode::Tracking);
  EXPECT_EQ(at.CD(), 1.0);
  EXPECT_FALSE(at.detected()) << "CD = 1 exactly is not a detection (eq. 23)";
  EXPECT_EQ(at.update(0, on(3, below(1.0))), Mode::Tracking);
  EXPECT_FALSE(at.detected());
  EXPECT_EQ(at.update(0, on(3, above(1.0))), Mode::Reacting);
  EXPECT_TRUE(at.detected());
}

TEST(CollisionMonitorAtEquality, RelaxedOnlyAboveRRelax) {
  for (const auto& [r, mode] : {std::pair{below(3.0), Mode::Reacting}, std::pair{3.0, Mode::Reacting},
                                std::pair{above(3.0), Mode::Relaxed}}) {
    CollisionMonitor m(paperThresholds(3, 4));
    EXPECT_EQ(m.update(0, on(1, r)), mode) << "r_CD = " << r;
  }
}

TEST(CollisionMonitorAtEquality, AbortedOnlyAboveRAbort) {
  for (const auto& [r, mode] : {std::pair{below(4.0), Mode::Relaxed}, std::pair{4.0, Mode::Relaxed},
                                std::pair{above(4.0), Mode::Aborted}}) {
    CollisionMonitor m(paperThresholds(3, 4));
    EXPECT_EQ(m.update(0, on(1, r)), mode) << "r_CD = " << r;
  }
  // Without relaxation the abort threshold is compared the same way.
  CollisionMonitor m(paperThresholds(0, 4));
  EXPECT_EQ(m.update(0, on(1, 4.0)), Mode::Reacting);
  EXPECT_EQ(m.update(0, on(1, above(4.0))), Mode::Aborted);
}

TEST(CollisionMonitorAtEquality, HysteresisBandIsLeftAtItsLowerEdge) {
  // r_relax = 3, band 0.5: relaxed while r_CD > 2.5, so exactly 2.5 leaves.
  for (const auto& [r, mode] : {std::pair{above(2.5), Mode::Relaxed}, std::pair{2.5, Mode::Reacting},
                                std::pair{below(2.5), Mode::Reacting}}) {
    CollisionMonitor m(paperThresholds(3, 4, 0.5));
    ASSERT_EQ(m.update(0, on(1, 3.5)), Mode::Relaxed);
    EXPECT_EQ(m.update(1e-3, on(1, r)), mode) << "r_CD = " << r;
  }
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

namespace lwr {
namespace {

// The dynamic thresholds against a hand computation, joint by joint:
// r_low,j = s r_low,j + a_j |q̇_j| + b_j |q̈_ref,j| + c_j |τ_j| with every
// input of mixed sign.
TEST(CollisionMonitorThresholds, DynamicFormulaPerJoint) {
  MonitorConfig c = paperThresholds(0, 0);
  c.r_low_scale = 0.5;
  c.r_low_qd << 1, 0, 2, 0, 0.5, 0, 0.25;
  c.r_low_qdd << 0, 0.1, 0, 0.2, 0, 0, 0.05;
  c.r_low_tau << 0.1, 0.1, 0, 0, 0.2, 0.3, 0;
  ThresholdInputs in;
  in.qd << -1, 2, 0.5, -3, 4, 1, -2;
  in.qdd_ref << 5, -10, 3, 2, -1, 7, 20;
  in.tau_model << -20, 30, 5, 1, -2.5, 10, 3;
  // s r_low = (1, 1, 0.5, 0.5, 0.5, 0.2, 0.2).
  const double expected[7] = {1 + 1 * 1 + 0.1 * 20,  1 + 0.1 * 10 + 0.1 * 30,  0.5 + 2 * 0.5,  0.5 + 0.2 * 2,
                              0.5 + 0.5 * 4 + 0.2 * 2.5, 0.2 + 0.3 * 10, 0.2 + 0.25 * 2 + 0.05 * 20};
  const Vec7 r_low = dynamicThresholds(c, in);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(r_low[j], expected[j], 1e-14) << "joint " << j + 1;
  CollisionMonitor m(c);
  ASSERT_TRUE(m.dynamic());
  // Joint 3: 1.4 N*m is above the static 0.5 and below the dynamic 1.5.
  EXPECT_EQ(m.update(0, on(2, 1.4), in), Mode::Tracking);
  EXPECT_EQ(m.thresholds(), r_low);
  EXPECT_DOUBLE_EQ(m.CD(), 1.4 / 1.5);
  EXPECT_EQ(m.update(1e-3, on(2, 1.6), in), Mode::Reacting);
  // The thresholds follow the inputs tick by tick: at rest they fall back to s r_low.
  EXPECT_EQ(m.update(2e-3, on(2, 0.6), ThresholdInputs{}), Mode::Reacting);
  EXPECT_EQ(m.thresholds(), detectionThresholds(c));
}

// Coefficients 0 (the defaults): the thresholds are r_low_scale r_low itself
// whatever the inputs, even non-finite ones.
TEST(CollisionMonitorThresholds, DefaultsAreStatic) {
  const MonitorConfig defaults;
  EXPECT_EQ(defaults.r_low_qd, Vec7::Zero());
  EXPECT_EQ(defaults.r_low_qdd, Vec7::Zero());
  EXPECT_EQ(defaults.r_low_tau, Vec7::Zero());
  EXPECT_EQ(defaults.spike_ticks, 1);
  CollisionMonitor m(paperThresholds(0, 0));
  EXPECT_FALSE(m.dynamic());
  ThresholdInputs in;
  in.qd.setConstant(std::numeric_limits<double>::infinity());
  in.tau_model.setConstant(100.0);
  m.update(0, on(3, 0.5), in);
  EXPECT_EQ(m.thresholds(), paperThresholds(0, 0).r_low);
  EXPECT_DOUBLE_EQ(m.CD(), 0.5);
}

// Spike rejection, m = 3: a spike of one tick (or of m − 1) is no detection;
// a step is detected at its m-th tick, m − 1 ticks after it began.
TEST(CollisionMonitorThresholds, SpikeTicksRejectSpikesAndDelayAStepByMMinusOneTicks) {
  for (int m_ticks : {1, 2, 3, 5}) {
    MonitorConfig c = paperThresholds(0, 0);
    c.spike_ticks = m_ticks;
    CollisionMonitor spike(c);
    // Spikes of m − 1 ticks, separated by one quiet tick.
    for (int rep = 0; rep < 3 && m_ticks > 1; ++rep) {
      for (int k = 0; k < m_ticks - 1; ++k) {
        spike.update(0, on(3, 5.0));
        EXPECT_GT(spike.CD(), 1.0);  // CD itself is not filtered
        EXPECT_FALSE(spike.detecting()) << "m = " << m_ticks;
      }
      EXPECT_EQ(spike.update(0, on(3, 0.2)), Mode::Tracking);
    }
    EXPECT_FALSE(spike.detected()) << "m = " << m_ticks;
    CollisionMonitor step(c);
    step.update(0, Vec7::Zero());
    int first = -1;
    std::vector<ModeChange> ev;
    for (int k = 0; k < 10; ++k) {
      step.update(1e-3 * k, on(5, 1.0));  // above r_low,6 = 0.4 from k = 0 on
      if (step.lastChange()) ev.push_back(*step.lastChange());
      if (first < 0 && step.detecting()) first = k;
    }
    EXPECT_EQ(first, m_ticks - 1) << "m = " << m_ticks;
    ASSERT_EQ(ev.size(), 1u);
    EXPECT_EQ(ev[0].mode, Mode::Reacting);
    EXPECT_EQ(ev[0].joint, 6);
    EXPECT_DOUBLE_EQ(ev[0].t_s, 1e-3 * (m_ticks - 1));
    // Falling below the threshold ends the detection at once.
    EXPECT_EQ(step.update(0.02, on(5, 0.3)), Mode::Tracking);
  }
}

// Spike rejection applies to the detection CD > 1 only: r_relax and r_abort
// act on the tick r_CD crosses them (docs/design.md sec. 5).
TEST(CollisionMonitorThresholds, RelaxAndAbortAreNotDelayed) {
  MonitorConfig c = paperThresholds(3, 4);
  c.spike_ticks = 4;
  CollisionMonitor m(c);
  EXPECT_EQ(m.update(0, on(1, 3.5)), Mode::Relaxed);  // first tick above r_relax
  EXPECT_FALSE(m.detecting());
  EXPECT_EQ(m.update(1e-3, on(1, 2.5)), Mode::Tracking);  // CD > 1 for 2 ticks < 4
  EXPECT_EQ(m.update(2e-3, on(1, 2.5)), Mode::Tracking);
  EXPECT_EQ(m.update(3e-3, on(1, 2.5)), Mode::Reacting);  // the 4th tick in a row
  EXPECT_EQ(m.update(4e-3, on(1, 4.5)), Mode::Aborted);
}

// The median filter of length m on r (monitor.spike_filter median): a single
// tick spike (up to (m − 1)/2 ticks) is no detection, a step is detected
// (m − 1)/2 ticks after it began, CD stays unfiltered and relax is undelayed.
TEST(CollisionMonitorThresholds, MedianRejectsASpikeAndDelaysAStepByHalfTheWindow) {
  for (int m_ticks : {1, 3, 5, 7}) {
    MonitorConfig c = paperThresholds(3, 0);
    c.spike_filter = "median";
    c.spike_ticks = m_ticks;
    CollisionMonitor spike(c);
    for (int k = 0; k < 10; ++k) {
      const bool in_spike = k >= 4 && k < 4 + std::max(1, (m_ticks - 1) / 2);  // one tick for m = 1
      spike.update(1e-3 * k, on(3, in_spike ? 2.5 : 0.2));  // 2.5: above r_low,4 = 1, below r_relax
      if (in_spike) EXPECT_GT(spike.CD(), 1.0);
    }
    EXPECT_EQ(spike.detected(), m_ticks == 1) << "m = " << m_ticks;
    CollisionMonitor step(c);
    int first = -1;
    for (int k = 0; k < 12 && first < 0; ++k)
      if (step.update(1e-3 * k, on(3, k >= 2 ? 2.5 : 0.2)) == Mode::Reacting) first = k;
    EXPECT_EQ(first, 2 + (m_ticks - 1) / 2) << "m = " << m_ticks;
    CollisionMonitor relax(c);
    EXPECT_EQ(relax.update(0, on(1, 3.5)), Mode::Relaxed);  // r_CD > r_relax acts at once
  }
  MonitorConfig even = paperThresholds(0, 0);
  even.spike_filter = "median";
  even.spike_ticks = 4;
  EXPECT_THROW(CollisionMonitor{even}, std::invalid_argument);
}

TEST(CollisionMonitorThresholds, BadCoefficientsNameTheOption) {
  const auto message = [](MonitorConfig c) {
    try {
      CollisionMonitor m(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  MonitorConfig c = paperThresholds(0, 0);
  c.r_low_qd[2] = -1;
  EXPECT_NE(message(c).find("monitor.r_low_qd"), std::string::npos);
  c = paperThresholds(0, 0);
  c.r_low_qdd[0] = -1;
  EXPECT_NE(message(c).find("monitor.r_low_qdd"), std::string::npos);
  c = paperThresholds(0, 0);
  c.r_low_tau[6] = -0.1;
  EXPECT_NE(message(c).find("monitor.r_low_tau"), std::string::npos);
  c = paperThresholds(0, 0);
  c.spike_ticks = 0;
  EXPECT_NE(message(c).find("monitor.spike_ticks"), std::string::npos);
}

}  // namespace
}  // namespace lwr
