// Body-region obstacles (contact/obstacle_contact.h, ISO/TS 15066's two-body
// model): the plant beyond 7 mobilities (the implicit armature against the
// constrained rotor bodies, Newton's third law on the region's point mass),
// and the closed form of a short elastic impact between the arm and a free
// region, F = v sqrt(μ k_H), μ = m_u m_H / (m_u + m_H), with the arm's
// effective mass m_u = (nᵀ J M⁻¹ Jᵀ n)⁻¹ from the Eigen kernels (model/crba,
// model/jacobian), not from Simbody. No controller: the arm starts at rest in
// zero gravity with zero torque, so nothing but the contact acts.
#include <gtest/gtest.h>

#include "contact/obstacle_contact.h"
// Eigen side after Simbody (docs/design.md sec. 9.3).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/crba.h"
#include "model/iso15066_regions.h"
#include "model/jacobian.h"
#include "model/kinematics.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

LwrParameters weightless() {
  LwrParameters p = test::defaultParams();
  p.gravity_m_per_s2 = Vec3::Zero();
  return p;
}

Vec3 capsulePoint(const Model& model, const Data& d, int k, const Vec3& p_link) {
  const Pose pose = linkPose(model, d, k);
  return pose.p + pose.R * p_link;
}

// A hand region (sphere of 4 cm) 1 mm off link 4's capsule, beside the middle
// of its axis, along a direction n normal to the axis; `speed` towards it.
struct HandSetup {
  ObstacleConfig hand;
  Vec3 n, point;  // the normal (from the link to the hand) and the contact point
  int link = 3;
};

HandSetup handBesideLink(const LwrParameters& p, const Vec7& q, double speed, const std::string& support) {
  const Model model = buildModel(p);
  Data d;
  forwardKinematics(model, d, q);
  HandSetup s;
  const CollisionCapsule& cap = p.capsules[static_cast<std::size_t>(s.link)];
  const Vec3 a = capsulePoint(model, d, s.link, cap.p0_m), b = capsulePoint(model, d, s.link, cap.p1_m);
  const Vec3 e = (b - a).normalized();
  s.n = e.cross(Vec3(0, 0, 1)).normalized();
  const Vec3 axis = 0.5 * (a + b);
  s.point = axis + cap.radius_m * s.n;
  s.hand.region = "hand";
  s.hand.region_support = support;
  s.hand.radius = 0.04;
  s.hand.center = s.point + (0.001 + s.hand.radius) * s.n;
  if (support == "free") {
    s.hand.motion = "velocity";
    s.hand.velocity = -speed * s.n;
  }
  return s;
}

double effectiveMass(const LwrParameters& p, const Vec7& q, int link, const Vec3& point, const Vec3& n) {
  const Model model = buildModel(p);
  Data d;
  forwardKinematics(model, d, q);
  const Mat3x7 J = linkPointJacobian(d, link, point);
  const Mat7 M = crba(model, d, q);
  const Vec7 Jn = J.transpose() * n;
  return 1.0 / Jn.dot(M.ldlt().solve(Jn));
}

Vec3 accelerationOf(const ObstacleContact& c, const SimTK::State& s) {
  const SimTK::MobilizedBody& b = c.body(0);
  return Vec3(b.getOneUDot(s, 0), b.getOneUDot(s, 1), b.getOneUDot(s, 2));
}

Vec7 jointAccelerations(const SimbodyPlant& plant, const SimTK::State& s) {
  Vec7 a;
  for (int k = 0; k < kNumJoints; ++k) a[k] = plant.link(k).getOneUDot(s, 0);
  return a;
}

// The implicit armature over 10 mobilities against the constrained rotor
// bodies, with the hand pressed 2 mm into link 4 at random joint speeds and
// torques; and the hand's acceleration is the contact force on it over m_H.
TEST(BodyRegion, ArmatureBeyondSevenMobilitiesMatchesTheRotorBodies) {
  const LwrParameters& p = test::defaultParams();
  const Vec7 q = test::sceneTestStart();
  HandSetup su = handBesideLink(p, q, 0.3, "free");
  su.hand.center -= 0.003 * su.n;  // 2 mm deep
  SimbodyPlant implicit(p), constrained(p, RotorModel::ConstrainedBodies);
  ObstacleContact ci(implicit, p, su.hand), cc(constrained, p, su.hand);
  implicit.addBodyForceSource(&ci);
  constrained.addBodyForceSource(&cc);
  EXPECT_EQ(implicit.numPointMasses(), 1);
  SimTK::State si = implicit.initialize(), sk = constrained.initialize();
  EXPECT_EQ(si.getNU(), kNumJoints + 3);
  test::StateSampler sampler(p);
  for (int trial = 0; trial < 10; ++trial) {
    const test::RandomState rs = sampler.next();
    const Vec7 qd = 0.1 * rs.qd;  // small: stay in contact over the sample
    for (SimTK::State* s : {&si, &sk}) {
      SimbodyPlant& plant = s == &si ? implicit : constrained;
      ObstacleContact& c = s == &si ? ci : cc;
      plant.setJointState(*s, q, qd);
      c.setInitialState(*s);
      plant.setJointTorques(*s, rs.x);
      plant.system().realize(*s, SimTK::Stage::Acceleration);
    }
    const ContactSnapshot snap = ci.evaluate(si);
    ASSERT_TRUE(snap.links[static_cast<std::size_t>(su.link)].active);
    EXPECT_NEAR(snap.links[static_cast<std::size_t>(su.link)].normal_force_N, 75e3 * 0.002, 1e-6 * 150.0);
    EXPECT_TRUE(test::nearNormwise(jointAccelerations(implicit, si), jointAccelerations(constrained, sk), 1e-9));
    const Vec3 a = accelerationOf(ci, si);
    EXPECT_TRUE(test::nearNormwise(a, accelerationOf(cc, sk), 1e-9));
    EXPECT_TRUE(test::nearNormwise(a, Vec3(-snap.total_force_N / 0.6), 1e-12));
    EXPECT_NEAR(su.hand.velocity.norm(), 0.3, 1e-12);
  }
}

// Integrates the plant (RK-Merson, accuracy 1e-10) and returns the largest
// contact force on the arm, sampled every 10 µs.
double peakForce(SimbodyPlant& plant, const ObstacleContact& contact, SimTK::State s, double duration) {
  SimTK::RungeKuttaMersonIntegrator integ(plant.system());
  integ.setAccuracy(1e-10);
  SimTK::TimeStepper ts(plant.system(), integ);
  ts.initialize(s);
  double peak = 0.0;
  for (int i = 1; i * 1e-5 <= duration; ++i) {
    ts.stepTo(i * 1e-5);
    const SimTK::State& now = integ.getState();
    plant.system().realize(now, SimTK::Stage::Velocity);
    peak = std::max(peak, contact.evaluate(now).total_force_N.norm());
  }
  return peak;
}

TEST(BodyRegion, FreeRegionImpactPeaksAtTheTwoBodyClosedForm) {
  const LwrParameters p = weightless();
  const Vec7 q = test::sceneTestStart();
  const BodyRegion& hand = *findBodyRegion("hand");
  for (double v : {0.1, 0.3, 1.0}) {
    const HandSetup su = handBesideLink(p, q, v, "free");
    SimbodyPlant plant(p);
    ObstacleContact contact(plant, p, su.hand);
    plant.addBodyForceSource(&contact);
    SimTK::State s = plant.initialize();
    plant.setJointState(s, q, Vec7::Zero());
    contact.setInitialState(s);
    const double m_u = effectiveMass(p, q, su.link, su.point, su.n);
    const double mu = m_u * hand.mass_kg / (m_u + hand.mass_kg);
    const double F_closed = v * std::sqrt(mu * hand.stiffness_N_per_m);
    // The contact lasts half a period, π sqrt(μ/k_H) (about 8 ms); 1 mm to close first.
    const double F = peakForce(plant, contact, s, 0.001 / v + 2.0 * M_PI * std::sqrt(mu / hand.stiffness_N_per_m));
    std::printf("free hand at %.1f m/s on link 4: m_u %.4f kg, mu %.4f kg, F_peak %.5g N, closed form %.5g N (%+.3f %%)\n",
                v, m_u, mu, F, F_closed, 100.0 * (F / F_closed - 1.0));
    EXPECT_NEAR(F / F_closed, 1.0, 0.02) << "v = " << v;
  }
}

// Clamped (the quasi-static case): the region cannot recoil, so the arm
// alone moves, μ = m_u; the arm is given the speed here (q̇ along the
// least-norm solution of J q̇ = -v n), the region fixed.
TEST(BodyRegion, ClampedRegionImpactPeaksAtTheArmsEffectiveMass) {
  const LwrParameters p = weightless();
  const Vec7 q = test::sceneTestStart();
  const double v = 0.3;
  const HandSetup su = handBesideLink(p, q, v, "clamped");
  const Model model = buildModel(p);
  Data d;
  forwardKinematics(model, d, q);
  const Mat3x7 J = linkPointJacobian(d, su.link, su.point);
  const Vec3 target = v * su.n;  // the arm's point moves towards the hand
  const Vec7 qd = J.transpose() * (J * J.transpose()).ldlt().solve(target);
  SimbodyPlant plant(p);
  ObstacleContact contact(plant, p, su.hand);
  plant.addBodyForceSource(&contact);
  EXPECT_EQ(plant.numPointMasses(), 0);
  SimTK::State s = plant.initialize();
  plant.setJointState(s, q, qd);
  const double m_u = effectiveMass(p, q, su.link, su.point, su.n);
  const double k = findBodyRegion("hand")->stiffness_N_per_m;
  const double F_closed = v * std::sqrt(m_u * k);
  const double F = peakForce(plant, contact, s, 0.001 / v + 2.0 * M_PI * std::sqrt(m_u / k));
  std::printf("clamped hand, arm at %.1f m/s: m_u %.4f kg, F_peak %.5g N, closed form %.5g N (%+.3f %%)\n", v, m_u, F,
              F_closed, 100.0 * (F / F_closed - 1.0));
  EXPECT_NEAR(F / F_closed, 1.0, 0.02);
}

}  // namespace
}  // namespace lwr
