// The ISO/TS 15066 verdict (analysis/iso15066_verdict.h) against numbers
// computed by hand from its definitions and the standard's values for the
// hand (Table A.2: F_qs 140 N, p_qs 190 N/cm²; Table A.3: k 75 N/mm,
// m_H 0.6 kg): a 4 cm sphere with the hand's linear spring pressing a link
// capsule of 6 cm radius with F = 140 N at v_n = 0.5 m/s, a 16 kg arm
// (m_R = 8 kg) whose effective mass at the contact is 10 kg:
//   force    140 / 280 = 0.5
//   pressure δ = 140/75000 = 1.86667 mm, R = (1/0.06 + 1/0.04)⁻¹ = 24 mm,
//            A = π (2 R δ − δ²) = 2.70540e-4 m², p = 517483.6 Pa,
//            p / (2 · 190e4 Pa) = 0.136180
//   energy   E = 140² / (2 · 75000) = 0.130667 J, / (280² / 150000) = 0.25
//   speed    μ = (1/8 + 1/0.6)⁻¹ = 0.558140 kg, v_max = 280 / sqrt(μ k) =
//            1.368535 m/s, 0.5 / v_max = 0.365354; with m_u = 10 kg:
//            μ = 0.566038 kg, ratio 0.367930.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/iso15066_verdict.h"

namespace lwr {
namespace {

Iso15066Obstacle handSphere() {
  Iso15066Obstacle o;
  o.region = findBodyRegion("hand");
  o.stiffness = 75e3;
  o.exponent = 1.0;
  o.radius_m = 0.04;
  return o;
}

TEST(Iso15066Verdict, RatiosOfAHandContactComputedByHand) {
  const Iso15066Verdict v = iso15066RegionVerdict(handSphere(), 140.0, 0.06, 0.5, 8.0, 10.0);
  EXPECT_EQ(v.region, "hand");
  EXPECT_EQ(v.verdict, "pass");
  EXPECT_NEAR(v.force_ratio, 0.5, 1e-12);
  EXPECT_NEAR(v.pressure_Pa, 517483.56, 0.01);
  EXPECT_NEAR(v.pressure_ratio, 0.1361799, 1e-6);
  EXPECT_NEAR(v.energy_ratio, 0.25, 1e-12);
  EXPECT_NEAR(v.speed_limit_m_per_s, 1.3685353, 1e-6);
  EXPECT_NEAR(v.speed_ratio, 0.3653541, 1e-6);
  EXPECT_NEAR(v.speed_ratio_effective, 0.3679301, 1e-6);
}

TEST(Iso15066Verdict, EachRatioAboveOneFailsAndTheSkullFailsOnAnyContact) {
  // 300 N: above F_T = 280 N.
  EXPECT_EQ(iso15066RegionVerdict(handSphere(), 300.0, 0.06, 0.5, 8.0, 10.0).verdict, "fail");
  // 1.4 m/s: above v_max = 1.3685 m/s (m_R = 8 kg), force fine.
  const Iso15066Verdict fast = iso15066RegionVerdict(handSphere(), 140.0, 0.06, 1.4, 8.0, 10.0);
  EXPECT_GT(fast.speed_ratio, 1.0);
  EXPECT_EQ(fast.verdict, "fail");
  // A flat obstacle (a box) with the hand's spring: R = r_link, the patch grows, the pressure falls.
  Iso15066Obstacle flat = handSphere();
  flat.radius_m = 0.0;
  const double d = 140.0 / 75e3, A = M_PI * (2.0 * 0.06 * d - d * d);
  EXPECT_NEAR(iso15066RegionVerdict(flat, 140.0, 0.06, 0.5, 8.0, 10.0).pressure_Pa, 140.0 / A, 1e-6);
  // The skull: any contact fails, even 1 N at 1 mm/s; no contact passes.
  Iso15066Obstacle skull = handSphere();
  skull.region = findBodyRegion("skull_forehead");
  skull.stiffness = 150e3;
  const Iso15066Verdict touch = iso15066RegionVerdict(skull, 1.0, 0.06, 0.001, 8.0, 10.0);
  EXPECT_LT(touch.force_ratio, 0.01);
  EXPECT_EQ(touch.verdict, "fail");
  EXPECT_EQ(iso15066RegionVerdict(skull, 0.0, 0.06, NAN, 8.0, 10.0).verdict, "pass");
}

TEST(Iso15066Verdict, RunVerdictTakesThePeakOfTheRegionsForceAndIsNaWithoutARegion) {
  RunResult run;
  run.t = {0.0, 0.001, 0.002};
  run.obstacle_force.assign(3, ObstacleVec3{});
  run.obstacle_link.assign(3, ObstacleInt{});
  run.obstacle_force[1][1] = Vec3(0.0, 84.0, 112.0);  // obstacle 2, 140 N on link 4
  run.obstacle_link[1][1] = 4;
  run.obstacle_force[2][0] = Vec3(500.0, 0.0, 0.0);  // obstacle 1 (no region): not judged
  const MetricList metrics = {{"impact_speed_normal_m_per_s", 0.5}, {"peak_contact_force_N", 500.0}};
  Iso15066Context ctx;
  ctx.num_obstacles = 2;
  ctx.link_radius_m.fill(0.01);
  ctx.link_radius_m[3] = 0.06;
  ctx.robot_mass_kg = 16.0;
  ctx.effective_mass_kg = 10.0;
  EXPECT_EQ(iso15066Verdict(run, metrics, ctx).verdict, "n/a");
  ctx.obstacles[1] = handSphere();
  const Iso15066Verdict v = iso15066Verdict(run, metrics, ctx);
  EXPECT_EQ(v.region, "hand");
  EXPECT_EQ(v.verdict, "pass");
  EXPECT_NEAR(v.force_ratio, 0.5, 1e-12);
  EXPECT_NEAR(v.pressure_ratio, 0.1361799, 1e-6);  // link 4's radius
  EXPECT_NEAR(v.speed_ratio, 0.3653541, 1e-6);     // m_R = 16/2 kg
  appendIso15066(v, run);
  EXPECT_EQ(metricValue(run.metrics, "iso15066_force_ratio"), v.force_ratio);
  ASSERT_EQ(run.text_metrics.size(), 2u);
  EXPECT_EQ(run.text_metrics[1].second, "pass");
}

}  // namespace
}  // namespace lwr
