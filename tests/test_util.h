#pragma once
// Shared helpers for the tests: seeded random states within the joint
// limits, and the norm-wise comparison of docs/design.md sec. 10.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "model/lwr_parameters.h"
#include "model/types.h"

namespace lwr::test {

inline const LwrParameters& defaultParams() {
  static const LwrParameters p = loadLwrParameters(defaultModelFile());
  return p;
}

// The shipped model file's text (for tests that edit it).
inline std::string shippedModelText() {
  std::ifstream in(defaultModelFile());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The start configuration of the scene tests: flange at (0.55, −0.445, 0.35) m,
// tool pointing down, elbow up (found with experiments/sim/inverse_kinematics).
// Along the default line its joint 7 runs past +170°.
inline Vec7 sceneTestStart() {
  Vec7 q;
  q << -0.5053, -1.0109, -0.4274, 0.8662, 0.3706, -1.3248, 2.3046;
  return q;
}

struct RandomState {
  Vec7 q, qd, x;
};

// Uniform q inside the position limits, q̇ inside ± the velocity limits, and a
// second random vector x of the same scale. Fixed seed: failures reproduce.
class StateSampler {
 public:
  explicit StateSampler(const LwrParameters& p, unsigned seed = 20081013u) : p_(p), rng_(seed) {}
  RandomState next() {
    RandomState s;
    for (int i = 0; i < kNumJoints; ++i) {
      s.q[i] = uniform(p_.q_min_rad[i], p_.q_max_rad[i]);
      s.qd[i] = uniform(-p_.qd_max_rad_per_s[i], p_.qd_max_rad_per_s[i]);
      s.x[i] = uniform(-p_.qd_max_rad_per_s[i], p_.qd_max_rad_per_s[i]);
    }
    return s;
  }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

 private:
  const LwrParameters& p_;
  std::mt19937_64 rng_;
};

constexpr int kNumRandomStates = 200;

// The message of the E that f throws ("" if it throws none).
template <class E, class F>
std::string thrownMessage(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

// ‖a − b‖∞ ≤ tol · max(1, ‖b‖∞).
template <class A, class B>
::testing::AssertionResult nearNormwise(const A& a, const B& b, double tol) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "‖a − b‖∞ = " << err << " > " << tol << " · " << scale << "\n a = "
                                       << a.transpose() << "\n b = " << b.transpose();
}

}  // namespace lwr::test
