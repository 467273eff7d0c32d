// The Hunt-Crossley sphere-capsule law on its own: geometry, F = k δⁿ (1 + 3/2 c δ̇),
// clamping, and that the undamped force is the gradient of its potential.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/sphere_capsule.h"

namespace lwr {
namespace {

ObstacleConfig paperSphere() {
  ObstacleConfig s;
  s.center = Vec3(0.4, -0.1, 0.6);
  return s;  // the table's defaults: 8 cm diameter, 1e4 N/m, n = 1, c = 0
}

// A capsule held at depth δ across its middle: F = k δ along the centre line.
TEST(SphereCapsule, StaticPenetrationAlongTheCentreLine) {
  const ObstacleConfig s = paperSphere();
  const double r = 0.07;
  for (double delta : {1e-4, 3e-3, 0.012}) {
    // Axis along x, offset from the centre by R + r - δ along -z.
    const double offset = s.radius + r - delta;
    const Vec3 a = s.center + Vec3(-0.1, 0.0, -offset), b = s.center + Vec3(0.1, 0.0, -offset);
    const CapsuleGeometry g = sphereCapsuleGeometry(s, a, b, r);
    EXPECT_NEAR(-g.gap_m, delta, 1e-15);
    EXPECT_LE((g.normal - Vec3(0, 0, -1)).norm(), 1e-15);
    EXPECT_LE((g.axis_point_m - (s.center + Vec3(0, 0, -offset))).norm(), 1e-15);
    // The contact point sits in the middle of the overlap.
    EXPECT_LE((g.point_m - (s.center + Vec3(0, 0, -(s.radius - delta / 2)))).norm(), 1e-15);
    EXPECT_DOUBLE_EQ(huntCrossleyForce(s, delta, 0.0), s.stiffness * delta);
  }
}

TEST(SphereCapsule, EndCapAndZeroLengthCapsule) {
  const ObstacleConfig s = paperSphere();
  // Sphere beyond the end b: the closest axis point is b, the normal points from the centre to b.
  const Vec3 a = s.center + Vec3(-0.3, 0.0, 0.0), b = s.center + Vec3(-0.1, 0.0, 0.0);
  const CapsuleGeometry g = sphereCapsuleGeometry(s, a, b, 0.07);
  EXPECT_LE((g.axis_point_m - b).norm(), 1e-15);
  EXPECT_NEAR(g.gap_m, 0.1 - 0.04 - 0.07, 1e-15);
  EXPECT_LE((g.normal - Vec3(-1, 0, 0)).norm(), 1e-15);
  // A sphere (zero-length capsule) of radius 0.08 at distance 0.1.
  const Vec3 c = s.center + Vec3(0.0, 0.06, 0.08);
  const CapsuleGeometry z = sphereCapsuleGeometry(s, c, c, 0.08);
  EXPECT_NEAR(z.gap_m, 0.1 - 0.12, 1e-15);
}

TEST(SphereCapsule, HuntCrossleyDampingTermAndClamp) {
  ObstacleConfig s = paperSphere();
  s.exponent = 1.5;
  s.damping = 0.2;
  const double delta = 4e-3;
  for (double rate : {-1.0, -0.5, 0.0, 0.7, 2.0}) {
    const double expected = std::max(0.0, 1e4 * std::pow(delta, 1.5) * (1.0 + 1.5 * 0.2 * rate));
    EXPECT_DOUBLE_EQ(huntCrossleyForce(s, delta, rate), expected) << "rate " << rate;
  }
  EXPECT_EQ(huntCrossleyForce(s, delta, -10.0), 0.0);  // pulling is clamped (1 + 1.5·0.2·(−10) < 0)
  EXPECT_EQ(huntCrossleyForce(s, -1e-3, 1.0), 0.0);    // no contact, no force
}

TEST(SphereCapsule, UndampedForceIsGradientOfPotential) {
  for (double n : {1.0, 1.5, 2.0}) {
    ObstacleConfig s = paperSphere();
    s.exponent = n;
    const double h = 1e-8;
    for (double delta : {1e-3, 5e-3, 0.02}) {
      const double dV = (huntCrossleyPotential(s, delta + h) - huntCrossleyPotential(s, delta - h)) / (2 * h);
      EXPECT_NEAR(dV, huntCrossleyForce(s, delta, 0.0), 1e-6 * huntCrossleyForce(s, delta, 0.0)) << "n " << n;
    }
  }
}

}  // namespace
}  // namespace lwr
