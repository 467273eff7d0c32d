// Spike rejection (model/spike_filter.h) against its documented delays and
// rejections, and the median against an independent sort of each window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "model/spike_filter.h"

namespace lwr {
namespace {

const Vec7 kLow = Vec7::Constant(1.0);

// r on joint 3 only (0-based 2): a signal in units of its threshold 1.
Vec7 onJoint3(double v) {
  Vec7 r = Vec7::Zero();
  r[2] = v;
  return r;
}

// The first tick at which the filter detects on `signal` (-1: never).
int firstDetection(SpikeFilterKind kind, int m, const std::vector<double>& signal) {
  SpikeFilter f(kind, m);
  for (std::size_t k = 0; k < signal.size(); ++k)
    if (f.update(onJoint3(signal[k]), kLow)) return static_cast<int>(k);
  return -1;
}

std::vector<double> stepAt(int k0, double height, int n = 40) {
  std::vector<double> s(static_cast<std::size_t>(n), 0.2);
  for (int k = k0; k < n; ++k) s[static_cast<std::size_t>(k)] = height;
  return s;
}

constexpr int kStep = 10;

TEST(SpikeFilter, ConsecutiveDetectsAStepMMinusOneTicksLate) {
  for (int m : {1, 2, 3, 5, 8}) EXPECT_EQ(firstDetection(SpikeFilterKind::Consecutive, m, stepAt(kStep, 3.0)), kStep + m - 1) << m;
}

TEST(SpikeFilter, MedianDetectsAStepHalfTheWindowLate) {
  for (int m : {1, 3, 5, 7, 9}) EXPECT_EQ(firstDetection(SpikeFilterKind::Median, m, stepAt(kStep, 3.0)), kStep + (m - 1) / 2) << m;
}

// A monotone rise through the threshold (the observer's first-order response):
// consecutive m − 1 ticks after the crossing, the median (m − 1)/2.
TEST(SpikeFilter, MonotoneRiseCostsTheSameDelaysAsAStep) {
  std::vector<double> rise(60);
  for (std::size_t k = 0; k < rise.size(); ++k) rise[k] = 2.0 * (1.0 - std::exp(-0.05 * static_cast<double>(k)));
  const int cross = firstDetection(SpikeFilterKind::Consecutive, 1, rise);
  ASSERT_GT(cross, 5);
  for (int m : {3, 5, 7}) {
    EXPECT_EQ(firstDetection(SpikeFilterKind::Consecutive, m, rise), cross + m - 1) << m;
    EXPECT_EQ(firstDetection(SpikeFilterKind::Median, m, rise), cross + (m - 1) / 2) << m;
  }
}

TEST(SpikeFilter, SingleTickSpikeRejectedByBoth) {
  std::vector<double> spike(40, 0.2);
  spike[kStep] = 50.0;
  EXPECT_EQ(firstDetection(SpikeFilterKind::Consecutive, 1, spike), kStep);  // no rejection: detected
  EXPECT_EQ(firstDetection(SpikeFilterKind::Consecutive, 2, spike), -1);
  EXPECT_EQ(firstDetection(SpikeFilterKind::Median, 3, spike), -1);
  // The longest rejected excursion: m − 1 ticks for consecutive, (m − 1)/2 for the median.
  for (int m : {3, 5, 7}) {
    std::vector<double> burst(40, 0.2), longer(40, 0.2);
    for (int k = 0; k < m - 1; ++k) burst[static_cast<std::size_t>(kStep + k)] = 50.0;
    for (int k = 0; k < m; ++k) longer[static_cast<std::size_t>(kStep + k)] = 50.0;
    EXPECT_EQ(firstDetection(SpikeFilterKind::Consecutive, m, burst), -1) << m;
    EXPECT_EQ(firstDetection(SpikeFilterKind::Consecutive, m, longer), kStep + m - 1) << m;
    std::vector<double> half(40, 0.2), half1(40, 0.2);
    for (int k = 0; k < (m - 1) / 2; ++k) half[static_cast<std::size_t>(kStep + k)] = 50.0;
    for (int k = 0; k <= (m - 1) / 2; ++k) half1[static_cast<std::size_t>(kStep + k)] = 50.0;
    EXPECT_EQ(firstDetection(SpikeFilterKind::Median, m, half), -1) << m;
    EXPECT_EQ(firstDetection(SpikeFilterKind::Median, m, half1), kStep + (m - 1) / 2) << m;
  }
}

// One noisy dip below the threshold inside a step: the median keeps its
// delay, the consecutive count starts again after the dip.
TEST(SpikeFilter, DipInsideAStep) {
  std::vector<double> s = stepAt(kStep, 3.0);
  s[kStep + 1] = 0.0;
  EXPECT_EQ(firstDetection(SpikeFilterKind::Median, 5, s), kStep + 2 + 1);  // the window needs 3 of 5 above
  EXPECT_EQ(firstDetection(SpikeFilterKind::Consecutive, 3, s), kStep + 2 + 2);
}

TEST(SpikeFilter, NegativeResidualsAndOtherJoints) {
  SpikeFilter f(SpikeFilterKind::Median, 3);
  Vec7 r = Vec7::Zero();
  r[6] = -0.5;
  const Vec7 low = Vec7::Constant(0.4);
  EXPECT_FALSE(f.update(r, low));  // window (0, 0, -0.5): median 0
  EXPECT_TRUE(f.update(r, low) && f.filtered()[6] == -0.5);
}

// The median of each window against a sort of its samples (zeros before the start).
TEST(SpikeFilter, MedianEqualsTheSortedMiddleOfEachWindow) {
  std::mt19937_64 g(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vec7> sig(50);
  for (Vec7& v : sig)
    for (int j = 0; j < kNumJoints; ++j) v[j] = n(g);
  const Vec7 low = Vec7::Constant(1.3);
  for (int m : {1, 3, 5, 9}) {
    SpikeFilter f(SpikeFilterKind::Median, m);
    for (std::size_t k = 0; k < sig.size(); ++k) {
      const bool det = f.update(sig[k], low);
      bool expected = false;
      for (int j = 0; j < kNumJoints; ++j) {
        std::vector<double> w;
        for (int i = 0; i < m; ++i) {
          const long idx = static_cast<long>(k) - i;
          w.push_back(idx >= 0 ? sig[static_cast<std::size_t>(idx)][j] : 0.0);
        }
        std::sort(w.begin(), w.end());
        ASSERT_EQ(f.filtered()[j], w[static_cast<std::size_t>(m / 2)]) << "m " << m << " tick " << k;
        expected = expected || std::abs(w[static_cast<std::size_t>(m / 2)]) > 1.3;
      }
      ASSERT_EQ(det, expected) << "m " << m << " tick " << k;
    }
  }
}

TEST(SpikeFilter, RejectsBadLengths) {
  EXPECT_THROW(SpikeFilter(SpikeFilterKind::Consecutive, 0), std::invalid_argument);
  EXPECT_THROW(SpikeFilter(SpikeFilterKind::Median, 4), std::invalid_argument);
  EXPECT_THROW(spikeFilterKind("mean"), std::invalid_argument);
  EXPECT_EQ(spikeFilterKind("median"), SpikeFilterKind::Median);
}

}  // namespace
}  // namespace lwr
