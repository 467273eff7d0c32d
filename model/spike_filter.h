#pragma once
// Spike rejection of the detection test (docs/design.md sec. 5): the test
// CD > 1 of eq. (23), CD = max_j |r̃_j| / r_low,j(t), on a filtered residual
// r̃, over m = monitor.spike_ticks ticks, in one of two ways:
//
//   consecutive: r̃ = r, and detection holds once CD > 1 at this tick and the
//                m − 1 ticks before it;
//   median:      r̃_j(k) = median of r_j(k − m + 1) ... r_j(k) (m odd; ticks
//                before the first count as r = 0, the observer's start), and
//                detection holds whenever CD > 1.
//
// Delay for a residual that rises monotonically through its threshold at
// tick k0 and stays above it (a step, or the observer's first-order rise on
// an impact), against m = 1: consecutive detects at k0 + m − 1, the median at
// k0 + (m − 1)/2, since the median of a monotone window is its middle sample
// r(k − (m − 1)/2). Rejected: consecutive, any excursion above the threshold
// shorter than m ticks; the median, any excursion of at most (m − 1)/2 ticks
// in a window that is otherwise below it. At equal rejected length L the two
// cost the same L ticks on a clean step (m = L + 1 against m = 2L + 1); a
// dip of d ticks below the threshold just after the step delays the median by
// d more ticks (d <= (m − 1)/2) but restarts the consecutive count (d + 1
// more).
//
// It lives in model/ because the monitor (strategies/) and the metrics
// (analysis/) must apply the same rule, and model/ is the layer both include.
#include <string>
#include <vector>

#include "model/types.h"

namespace lwr {

enum class SpikeFilterKind { Consecutive, Median };

// "consecutive" or "median" (monitor.spike_filter); throws
// std::invalid_argument naming the option otherwise.
SpikeFilterKind spikeFilterKind(const std::string& name);

class SpikeFilter {
 public:
  // m ticks (>= 1; odd for the median). Throws std::invalid_argument naming
  // monitor.spike_ticks otherwise. All memory is taken here: update() does
  // not allocate.
  SpikeFilter(SpikeFilterKind kind, int m);

  // One tick: the residual r and the tick's thresholds r_low,j(t) > 0;
  // returns whether detection holds at this tick.
  bool update(const Vec7& r, const Vec7& r_low);
  // The residual the last update() tested (r itself for consecutive).
  const Vec7& filtered() const { return filtered_; }

 private:
  SpikeFilterKind kind_;
  int m_;
  int above_ = 0;              // consecutive: ticks up to this one with CD > 1 (at most m)
  std::vector<Vec7> window_;   // median: the last m residuals, a ring
  std::size_t next_ = 0;       // median: the ring's oldest slot
  std::vector<double> sorted_; // median: scratch for one joint's window
  Vec7 filtered_ = Vec7::Zero();
};

}  // namespace lwr
