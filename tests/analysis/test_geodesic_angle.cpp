// The geodesic orientation error of analysis/metrics.h: the angle of the
// relative rotation between ZYX Euler triples, against rotations of known
// angle about known axes (Eigen's AngleAxis), across the ±π wrap.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/metrics.h"

namespace lwr {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(GeodesicAngle, SingleAxisRotations) {
  EXPECT_DOUBLE_EQ(geodesicAngleFromZYX(Vec3(0.4, 0.0, 0.0)), 0.4);
  EXPECT_NEAR(geodesicAngleFromZYX(Vec3(0.0, -0.7, 0.0)), 0.7, 1e-15);
  EXPECT_NEAR(geodesicAngleFromZYX(Vec3(0.0, 0.0, -2.5)), 2.5, 1e-15);
  EXPECT_NEAR(geodesicAngleFromZYX(Vec3(2.0 * kPi - 0.1, 0.0, 0.0)), 0.1, 1e-14);  // wraps
  EXPECT_EQ(geodesicAngleFromZYX(Vec3::Zero()), 0.0);
}

// Rotations of known angle θ about known axes, handed over as ZYX angles
// (Eigen's eulerAngles(2, 1, 0): R = Rz Ry Rx), must come back as θ, also
// tiny ones (where acos of the trace would lose half the digits) and ones
// near π.
TEST(GeodesicAngle, KnownAngleAxisRotations) {
  const std::vector<Vec3> axes = {Vec3(1, 2, 3).normalized(), Vec3(-0.3, 0.1, 0.9).normalized(),
                                  Vec3(0, 1, 1).normalized()};
  const std::vector<double> angles = {1e-7, 1e-3, 0.3, 1.2, 2.9, kPi - 1e-5};
  for (const Vec3& axis : axes) {
    for (double theta : angles) {
      const Mat3 R = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
      const Vec3 phi = R.eulerAngles(2, 1, 0);
      EXPECT_NEAR(geodesicAngleFromZYX(phi), theta, 1e-9 * theta + 1e-13)
          << "theta " << theta;
    }
  }
}

TEST(GeodesicAngle, BetweenTwoZYXOrientations) {
  EXPECT_NEAR(geodesicAngleBetweenZYX(Vec3(0.3, 0, 0), Vec3(0.1, 0, 0)), 0.2, 1e-15);
  // Across the ±π wrap of φ1: 0.1 apart, not 2π - 0.1.
  EXPECT_NEAR(geodesicAngleBetweenZYX(Vec3(kPi - 0.05, 0, 0), Vec3(-kPi + 0.05, 0, 0)), 0.1, 1e-14);
  // R(φ_a)ᵀ R(φ_b) for a general pair: the relative rotation is 0.5 rad
  // about a fixed axis, built on an arbitrary start.
  const Mat3 Ra = Eigen::AngleAxisd(0.8, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  const Mat3 Rb = Ra * Eigen::AngleAxisd(0.5, Vec3(0.2, 0.9, -0.1).normalized()).toRotationMatrix();
  EXPECT_NEAR(geodesicAngleBetweenZYX(Ra.eulerAngles(2, 1, 0), Rb.eulerAngles(2, 1, 0)), 0.5, 1e-12);
}

}  // namespace
}  // namespace lwr
