#pragma once
// A fixed set of random states inside the joint limits, cycled by every
// benchmark so no result can be hoisted out of the timed loop.
#include <array>
#include <random>

#include "model/lwr_parameters.h"

namespace lwr::bench {

struct States {
  static constexpr int kCount = 64;
  std::array<Vec7, kCount> q, qd, x;
  explicit States(const LwrParameters& p) {
    std::mt19937_64 rng(7);
    for (int n = 0; n < kCount; ++n)
      for (int i = 0; i < kNumJoints; ++i) {
        q[n][i] = std::uniform_real_distribution<double>(p.q_min_rad[i], p.q_max_rad[i])(rng);
        qd[n][i] = std::uniform_real_distribution<double>(-p.qd_max_rad_per_s[i], p.qd_max_rad_per_s[i])(rng);
        x[n][i] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
      }
  }
};

}  // namespace lwr::bench
