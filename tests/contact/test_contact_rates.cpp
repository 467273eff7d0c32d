// The witnesses of the contact peak (experiments/sim/plant_events.h): the
// penetration's rate δ̇ and acceleration δ̈ of ObstacleContact::normalMotion
// against central differences along the plant's own motion (q ± h q̇,
// u ± h u̇ from Simbody's forward dynamics), for a capsule touched inside its
// segment and at an end (the wrist sphere); and huntCrossleyForceRate
// against differences of huntCrossleyForce.
#include <gtest/gtest.h>

#include "contact/obstacle_contact.h"
// Eigen side after Simbody (docs/design.md sec. 9.3).
#include <cmath>

#include "contact/sphere_capsule.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

TEST(ContactRates, PenetrationRateAndAccelerationAreTheTimeDerivatives) {
  const LwrParameters& p = test::defaultParams();
  ObstacleConfig sphere;
  sphere.center = Vec3(0.3, -0.1, 0.6);
  SimbodyPlant plant(p);
  ObstacleContact contact(plant, p, sphere);
  SimTK::State s = plant.initialize();
  test::StateSampler sampler(p);
  int interior = 0, ends = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const test::RandomState rs = sampler.next();
    plant.setJointState(s, rs.q, rs.qd);
    plant.setJointTorques(s, rs.x);
    plant.system().realize(s, SimTK::Stage::Acceleration);
    const Vec7 qdd = [&] {
      Vec7 a;
      for (int k = 0; k < kNumJoints; ++k) a[k] = plant.link(k).getOneUDot(s, 0);
      return a;
    }();
    for (int k = 0; k < kNumJoints; ++k) {
      const ObstacleContact::NormalMotion m = contact.normalMotion(s, k, true);
      const double h = 1e-6;
      SimTK::State sp = s, sm = s;
      plant.setJointState(sp, rs.q + h * rs.qd, rs.qd + h * qdd);
      plant.setJointState(sm, rs.q - h * rs.qd, rs.qd - h * qdd);
      plant.system().realize(sp, SimTK::Stage::Velocity);
      plant.system().realize(sm, SimTK::Stage::Velocity);
      const ObstacleContact::NormalMotion mp = contact.normalMotion(sp, k, false),
                                          mm = contact.normalMotion(sm, k, false);
      const double rate_fd = (mp.depth_m - mm.depth_m) / (2 * h),
                   accel_fd = (mp.rate_m_per_s - mm.rate_m_per_s) / (2 * h);
      EXPECT_NEAR(m.depth_m, -contact.gap(s, k), 1e-12);
      EXPECT_NEAR(m.rate_m_per_s, rate_fd, 1e-6 * std::max(1.0, std::abs(rate_fd))) << "link " << k + 1;
      EXPECT_NEAR(m.accel_m_per_s2, accel_fd, 1e-5 * std::max(1.0, std::abs(accel_fd))) << "link " << k + 1;
      // Which case of the closest point this was.
      const CollisionCapsule& cap = p.capsules[static_cast<std::size_t>(k)];
      const SimTK::Vec3 a =
          plant.link(k).findStationLocationInGround(s, SimTK::Vec3(cap.p0_m.x(), cap.p0_m.y(), cap.p0_m.z()));
      const SimTK::Vec3 b =
          plant.link(k).findStationLocationInGround(s, SimTK::Vec3(cap.p1_m.x(), cap.p1_m.y(), cap.p1_m.z()));
      const Vec3 ab(b[0] - a[0], b[1] - a[1], b[2] - a[2]),
          ca(sphere.center.x() - a[0], sphere.center.y() - a[1], sphere.center.z() - a[2]);
      const double t = ab.squaredNorm() > 0 ? ca.dot(ab) / ab.squaredNorm() : 0.0;
      (t > 0.0 && t < 1.0 ? interior : ends) += 1;
    }
  }
  EXPECT_GT(interior, 0);
  EXPECT_GT(ends, 0);
}

TEST(ContactRates, HuntCrossleyForceRateIsTheTimeDerivative) {
  for (double n : {1.0, 1.5}) {
    for (double c : {0.0, 0.3}) {
      ObstacleConfig sphere;
      sphere.stiffness = 1e5;
      sphere.exponent = n;
      sphere.damping = c;
      const double d = 2e-3, v = 0.4, a = -30.0, h = 1e-7;
      const double fd =
          (huntCrossleyForce(sphere, d + h * v, v + h * a) - huntCrossleyForce(sphere, d - h * v, v - h * a)) / (2 * h);
      EXPECT_NEAR(huntCrossleyForceRate(sphere, d, v, a), fd, 1e-6 * std::abs(fd)) << "n " << n << " c " << c;
    }
  }
  ObstacleConfig sphere;
  sphere.damping = 1.0;
  EXPECT_EQ(huntCrossleyForceRate(sphere, 1e-3, -1.0, 5.0), 0.0);  // clamped at F = 0: no rate
  EXPECT_EQ(huntCrossleyForceRate(ObstacleConfig{}, 0.0, 0.5, 0.0), ObstacleConfig{}.stiffness * 0.5);  // onset, n = 1
}

}  // namespace
}  // namespace lwr
