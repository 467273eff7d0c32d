#pragma once
// Hand-built RunResults for the metrics tests: every series starts at zero
// and each test writes in the few samples that define its answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/metrics.h"

namespace lwr::test {

constexpr double kDt = 1e-3;  // 1 kHz ticks, as in the paper

// A quiet run of n ticks: at rest at q = 0, no contact, no error, tracking.
inline RunResult quietRun(std::size_t n) {
  RunResult run;
  run.name = "synthetic";
  for (std::size_t k = 0; k < n; ++k) run.t.push_back(static_cast<double>(k) * kDt);
  const Vec7 z7 = Vec7::Zero();
  run.q = run.qd = run.tau = run.tau_cmd = run.tau_ext = run.r = std::vector<Vec7>(n, z7);
  run.CD = run.r_CD = std::vector<double>(n, 0.0);
  run.x = run.x_d = std::vector<Vec6>(n, Vec6::Zero());
  run.e_pos = run.e_ori = std::vector<Vec3>(n, Vec3::Zero());
  std::array<Vec3, kNumJoints> z3;
  z3.fill(Vec3::Zero());
  run.contact_force = run.contact_point = std::vector<std::array<Vec3, kNumJoints>>(n, z3);
  run.penetration = run.penetration_rate = std::vector<Vec7>(n, z7);
  run.contact_force_total = std::vector<Vec3>(n, Vec3::Zero());
  run.contact_link = std::vector<int>(n, 0);
  run.mode = std::vector<int>(n, 0);
  return run;
}

// The LWR's torque limits (docs/design.md sec. 6), speed limits of 2 rad/s except
// 1 rad/s on joint 4, and position limits of -2 / +2.5 rad.
inline MetricsContext testContext() {
  Vec7 tau_max;
  tau_max << 200, 200, 100, 100, 100, 40, 40;
  Vec7 qd_max = Vec7::Constant(2.0);
  qd_max[3] = 1.0;
  return makeMetricsContext(qd_max, Vec7::Constant(-2.0), Vec7::Constant(2.5), tau_max);
}

// Link j (1-based) penetrates at tick k with a normal force of f newtons.
inline void touch(RunResult& run, std::size_t k, int link, double f, double depth = 1e-3) {
  const std::size_t j = static_cast<std::size_t>(link - 1);
  run.penetration[k][link - 1] = depth;
  run.contact_force[k][j] = Vec3(0.6 * f, 0.0, -0.8 * f);  // |.| = f, off-axis on purpose
}

inline double metric(const MetricList& m, const std::string& name) {
  const auto it = std::find_if(m.begin(), m.end(), [&](const auto& p) { return p.first == name; });
  EXPECT_NE(it, m.end()) << "missing metric " << name;
  return it == m.end() ? std::nan("") : it->second;
}

}  // namespace lwr::test
