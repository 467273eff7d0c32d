#include "model/spike_filter.h"

#include <algorithm>
#include <stdexcept>

namespace lwr {

SpikeFilterKind spikeFilterKind(const std::string& name) {
  if (name == "consecutive") return SpikeFilterKind::Consecutive;
  if (name == "median") return SpikeFilterKind::Median;
  throw std::invalid_argument("monitor.spike_filter: '" + name + "'; allowed: consecutive | median");
}

SpikeFilter::SpikeFilter(SpikeFilterKind kind, int m) : kind_(kind), m_(m) {
  if (m < 1) throw std::invalid_argument("monitor.spike_ticks: " + std::to_string(m) + "; allowed: >= 1");
  if (kind == SpikeFilterKind::Median) {
    if (m % 2 == 0)
      throw std::invalid_argument("monitor.spike_ticks: " + std::to_string(m) +
                                  " with monitor.spike_filter median; allowed: an odd number (1, 3, 5, ...)");
    window_.assign(static_cast<std::size_t>(m), Vec7::Zero());  // r = 0 before the first tick
    sorted_.resize(static_cast<std::size_t>(m));
  }
}

bool SpikeFilter::update(const Vec7& r, const Vec7& r_low) {
  if (kind_ == SpikeFilterKind::Consecutive) {
    filtered_ = r;
    // The monitor's own expression for CD (eq. 23), so that m = 1 is its test bit for bit.
    const bool above = r.cwiseAbs().cwiseQuotient(r_low).maxCoeff() > 1.0;
    above_ = above ? std::min(above_ + 1, m_) : 0;
    return above_ >= m_;
  }
  window_[next_] = r;
  next_ = (next_ + 1) % window_.size();
  const auto mid = sorted_.begin() + (m_ - 1) / 2;
  for (int j = 0; j < kNumJoints; ++j) {
    for (std::size_t i = 0; i < window_.size(); ++i) sorted_[i] = window_[i][j];
    std::nth_element(sorted_.begin(), mid, sorted_.end());
    filtered_[j] = *mid;
  }
  return filtered_.cwiseAbs().cwiseQuotient(r_low).maxCoeff() > 1.0;
}

}  // namespace lwr
