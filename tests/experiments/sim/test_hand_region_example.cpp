// experiments/examples/hand_region.ini: an anchored hand region (ISO/TS
// 15066, k_H = 75 N/mm, m_H = 0.6 kg) reaching into the paper's path,
// against the physics it shows:
//  - before the contact the hand is a mass on a spring and damper to its
//    set-point: m_H ẍ = k_a (x_s − x) + c_a (ẋ_s − ẋ), with ẍ, ẋ from central
//    differences of the recorded obstacle_position and x_s from the spline
//    of the options (contact/obstacle_motion.h); the hand starts on its
//    set-point;
//  - the impact peaks near the two-body closed form v_n sqrt(μ k_H), μ =
//    (1/m_u + 1/m_H)⁻¹, m_u the arm's effective mass (Eigen kernels) at the
//    first contact row: within 5 %, not 2 % as for the bare impact of
//    tests/contact/test_body_region.cpp, because here the controller, the
//    anchor and both bodies' accelerations act during the 8 ms contact;
//  - Simbody and CVODE (10 mobilities in its state) record the same impact
//    and the same verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "analysis/metrics.h"
#include "contact/obstacle_motion.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"
#include "model/crba.h"
#include "model/iso15066_regions.h"
#include "model/jacobian.h"
#include "model/kinematics.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

Scenario handExample() {
  return loadScenarioFile(std::string(LWR_SOURCE_DIR) + "/experiments/examples/hand_region.ini");
}

double attr(const RunResult& r, const std::string& name) { return metricValue(r.metrics, name); }
std::string text(const RunResult& r, const std::string& name) {
  for (const auto& [k, v] : r.text_metrics)
    if (k == name) return v;
  return "";
}

TEST(HandRegionExample, AnchoredHandFollowsItsSpringBeforeTheContact) {
  const Scenario sc = handExample();
  const RunResult r = runScenario(sc);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const double t_contact = attr(r, "first_contact_s");
  ASSERT_GT(t_contact, 0.3);
  const ObstacleMotion setpoint(sc.obstacle);
  const double m = findBodyRegion("hand")->mass_kg, h = sc.controlPeriod();
  EXPECT_TRUE(test::nearNormwise(r.obstacle_position[0][0], Vec3(sc.obstacle.center + setpoint.at(0.0).offset_m), 1e-15));
  double worst = 0.0, largest = 0.0;
  int rows = 0;
  for (std::size_t k = 1; k + 1 < r.numTicks() && r.t[k + 1] < t_contact; ++k) {
    const Vec3 x = r.obstacle_position[k][0], xm = r.obstacle_position[k - 1][0], xp = r.obstacle_position[k + 1][0];
    const Vec3 a = (xp - 2.0 * x + xm) / (h * h), v = (xp - xm) / (2.0 * h);
    // The spline's acceleration jumps at its first and last waypoint (it
    // leaves and reaches rest there), so ẍ has a kink: no central difference across it.
    if (std::abs(r.t[k] - sc.obstacle.waypoint_times[0]) < 1.5 * h || std::abs(r.t[k] - sc.obstacle.waypoint_times[1]) < 1.5 * h)
      continue;
    const ObstacleKinematics s = setpoint.at(r.t[k]);
    const Vec3 F = sc.obstacle.region_anchor_stiffness * (sc.obstacle.center + s.offset_m - x) +
                   sc.obstacle.region_anchor_damping * (s.velocity_m_per_s - v);
    worst = std::max(worst, (m * a - F).norm());
    largest = std::max(largest, F.norm());
    ++rows;
  }
  std::printf("hand before contact: %d rows, largest anchor force %.4f N, largest |m a - F| %.2e N\n", rows, largest,
              worst);
  EXPECT_GT(rows, 300);
  EXPECT_GT(largest, 0.5);
  EXPECT_LT(worst, 1e-3 * largest);
}

TEST(HandRegionExample, ImpactNearTheTwoBodyClosedFormAndTheSameWithCvode) {
  Scenario sc = handExample();
  const RunResult r = runScenario(sc);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  ASSERT_EQ(attr(r, "peak_contact_link"), 4.0);
  // m_u at the first row with a force on link 4, n against that force.
  std::size_t k = 0;
  while (k < r.numTicks() && r.contact_force[k][3].isZero()) ++k;
  ASSERT_LT(k, r.numTicks());
  const Model model = buildModel(test::defaultParams());
  Data d;
  forwardKinematics(model, d, r.q[k]);
  const Vec3 n = -r.contact_force[k][3].normalized();
  const Vec7 Jn = linkPointJacobian(d, 3, r.contact_point[k][3]).transpose() * n;
  const double m_u = 1.0 / Jn.dot(crba(model, d, r.q[k]).ldlt().solve(Jn));
  const BodyRegion& hand = *findBodyRegion("hand");
  const double mu = 1.0 / (1.0 / m_u + 1.0 / hand.mass_kg), v_n = attr(r, "impact_speed_normal_m_per_s");
  const double F = attr(r, "peak_contact_force_N"), F_closed = v_n * std::sqrt(mu * hand.stiffness_N_per_m);
  std::printf("hand impact: v_n %.4f m/s, m_u %.4f kg, mu %.4f kg, F_peak %.2f N, closed form %.2f N (%+.2f %%); "
              "verdict %s, force ratio %.3f, speed ratio %.3f / %.3f\n",
              v_n, m_u, mu, F, F_closed, 100.0 * (F / F_closed - 1.0), text(r, "iso15066_verdict").c_str(),
              attr(r, "iso15066_force_ratio"), attr(r, "iso15066_speed_ratio"),
              attr(r, "iso15066_speed_ratio_effective_mass"));
  EXPECT_GT(v_n, 0.5);
  EXPECT_NEAR(F / F_closed, 1.0, 0.05);
  EXPECT_EQ(text(r, "iso15066_region"), "hand");
  EXPECT_EQ(text(r, "iso15066_verdict"), "pass");
  EXPECT_NEAR(attr(r, "iso15066_force_ratio"), F / 280.0, 1e-12);
  // The runner's effective mass is the one computed here.
  EXPECT_NEAR(attr(r, "iso15066_speed_ratio_effective_mass"), v_n / (280.0 / std::sqrt(mu * 75e3)), 1e-9);

  sc.integrator.kind = "cvode";
  const RunResult c = runScenario(sc);
  ASSERT_TRUE(c.status.ok()) << c.status.text();
  EXPECT_NEAR(attr(c, "first_contact_s"), attr(r, "first_contact_s"), 1e-4);
  EXPECT_NEAR(attr(c, "peak_contact_force_N"), F, 0.01 * F);
  EXPECT_EQ(text(c, "iso15066_verdict"), "pass");
}

}  // namespace
}  // namespace lwr
