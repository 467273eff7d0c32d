// The contact events against the closed form of a short elastic impact: a
// linear undamped spring k between the obstacle and an arm moving at normal
// speed v_n peaks at F = v_n sqrt(k m_u) and gives the impulse 2 m_u v_n,
// with m_u = (nᵀ J_c M⁻¹ J_cᵀ n)⁻¹ the arm's effective mass at the contact
// point (M with the rotor inertias, eq. (1)), as long as the contact is so
// short that the configuration, the held torque, gravity and the velocity-
// product terms do not change it. m_u is computed here with the Eigen kernels
// (model/crba, model/jacobian), not with Simbody, at the onset configuration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "experiments/sim/simulator.h"
#include "model/crba.h"
#include "model/jacobian.h"
#include "model/kinematics.h"
#include "model/rigid_body_model.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

Vec7 testStart() { return test::sceneTestStart(); }

Vec3 capsuleEnd(const Model& model, const Data& d, int k, const Vec3& p_link) {
  const Pose pose = linkPose(model, d, k);
  return pose.p + pose.R * p_link;
}

// A short run (0.3 s, no rest) along +y whose wrist sphere (link 6) hits the
// obstacle head-on after 0.1 m, at about 0.5 m/s; strategy none (the
// controller does not react) and a 1 ns localisation window.
Scenario impactScenario(double stiffness) {
  const LwrParameters& p = test::defaultParams();
  const Model model = buildModel(p);
  Data d;
  forwardKinematics(model, d, testStart());
  const CollisionCapsule& wrist = p.capsules[5];
  Scenario sc;
  sc.trajectory.q_initial = testStart();
  sc.trajectory.rest_before = 0.0;
  sc.trajectory.rest_after = 0.0;
  sc.trajectory.duration = 0.3;
  sc.trajectory.length = 0.15;
  sc.strategy.kind = "none";
  sc.obstacle.stiffness = stiffness;
  sc.obstacle.exponent = 1.0;
  sc.obstacle.damping = 0.0;
  sc.obstacle.center = capsuleEnd(model, d, 5, wrist.p0_m) + Vec3(0.0, 0.1 + wrist.radius_m + sc.obstacle.radius, 0.0);
  sc.integrator.event_localization = 1e-9;
  return sc;
}

struct Impact {
  int link = 0;
  double t_onset = 0, v_n = 0, F_peak = 0, impulse = 0, t_loss = 0;
  int peaks = 0;
};

// The first contact's events (onset, its peaks, loss) of the run.
Impact firstImpact(const RunResult& r) {
  Impact im;
  for (const RunEvent& e : r.events) {
    if (im.link == 0 && e.kind == "contact_onset") {
      im.link = e.index;
      im.t_onset = e.t_s;
      im.v_n = e.value;
    } else if (im.link != 0 && e.index == im.link && e.kind == "contact_peak") {
      if (++im.peaks == 1) im.F_peak = e.value;
    } else if (im.link != 0 && e.index == im.link && e.kind == "contact_loss") {
      im.impulse = e.value;
      im.t_loss = e.t_s;
      break;
    }
  }
  return im;
}

// m_u at the onset: q from the row before it advanced by q̇ (the arm moves
// 1e-4 rad at most in that time), the contact point on the wrist sphere
// towards the obstacle, the normal from the obstacle's centre.
double effectiveMass(const Scenario& sc, const RunResult& r, const Impact& im) {
  const LwrParameters& p = test::defaultParams();
  const Model model = buildModel(p);
  std::size_t k = 0;
  while (k + 1 < r.numTicks() && r.t[k + 1] <= im.t_onset) ++k;
  const Vec7 q = r.q[k] + r.qd[k] * (im.t_onset - r.t[k]);
  Data d;
  forwardKinematics(model, d, q);
  const int link = im.link - 1;
  const CollisionCapsule& cap = p.capsules[static_cast<std::size_t>(link)];
  // The closest point of the capsule's axis to the obstacle's centre.
  const Vec3 a = capsuleEnd(model, d, link, cap.p0_m), b = capsuleEnd(model, d, link, cap.p1_m);
  const double len2 = (b - a).squaredNorm();
  const double s = len2 > 0 ? std::clamp((sc.obstacle.center - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
  const Vec3 axis = a + s * (b - a);
  const Vec3 n = (axis - sc.obstacle.center).normalized();
  const Vec3 point = sc.obstacle.center + sc.obstacle.radius * n;
  const Mat3x7 J = linkPointJacobian(d, link, point);
  const Mat7 M = crba(model, d, q);
  const Eigen::Matrix<double, 7, 1> Jn = J.transpose() * n;
  return 1.0 / Jn.dot(M.ldlt().solve(Jn));
}

TEST(ImpactClosedForm, PeakForceAndImpulseOfALinearElasticContact) {
  const LwrParameters& p = test::defaultParams();
  for (double k : {1e8, 1e9, 1e10, 1e11, 1e12}) {
    const Scenario sc = impactScenario(k);
    const RunResult r = simulateRun(sc, p, p);
    ASSERT_TRUE(r.status.ok()) << r.status.text();
    const Impact im = firstImpact(r);
    ASSERT_NE(im.link, 0) << "k = " << k;
    ASSERT_GT(im.t_loss, im.t_onset);
    ASSERT_EQ(im.peaks, 1) << "k = " << k;
    const double m_u = effectiveMass(sc, r, im);
    const double F_closed = im.v_n * std::sqrt(k * m_u), J_closed = 2.0 * m_u * im.v_n;
    std::printf(
        "link %d, k %.0e N/m: v_n %.4f m/s, m_u %.4f kg, contact %.3g s, F_peak %.6g N (closed form %.6g, %+.3f %%), "
        "impulse %.6g N*s (closed form %.6g, %+.3f %%)\n",
        im.link, k, im.v_n, m_u, im.t_loss - im.t_onset, im.F_peak, F_closed, 100 * (im.F_peak / F_closed - 1),
        im.impulse, J_closed, 100 * (im.impulse / J_closed - 1));
    EXPECT_GT(im.v_n, 0.2);
    EXPECT_NEAR(im.F_peak / F_closed, 1.0, 0.02) << "k = " << k;
    EXPECT_NEAR(im.impulse / J_closed, 1.0, 0.03) << "k = " << k;
    // Half a period of the contact oscillator.
    EXPECT_NEAR((im.t_loss - im.t_onset) / (M_PI * std::sqrt(m_u / k)), 1.0, 0.03) << "k = " << k;
  }
}

// Both integration paths record the same first impact.
TEST(ImpactClosedForm, SimbodyAndCvodeRecordTheSameImpact) {
  const LwrParameters& p = test::defaultParams();
  // Undamped, and with Hunt-Crossley damping (the peak's witness then needs δ̈).
  for (double c : {0.0, 0.5}) {
    Scenario sc = impactScenario(1e10);
    sc.obstacle.damping = c;
    sc.integrator.accuracy = 1e-9;
    const Impact a = firstImpact(simulateRun(sc, p, p));
    sc.integrator.kind = "cvode";
    const Impact b = firstImpact(simulateRun(sc, p, p));
    ASSERT_NE(a.link, 0);
    ASSERT_EQ(b.link, a.link);
    EXPECT_EQ(a.peaks, 1);
    EXPECT_EQ(b.peaks, 1);
    EXPECT_NEAR(a.t_onset, b.t_onset, 1e-6) << "c = " << c;
    EXPECT_NEAR(a.t_loss - a.t_onset, b.t_loss - b.t_onset, 0.01 * (a.t_loss - a.t_onset)) << "c = " << c;
    EXPECT_NEAR(a.v_n, b.v_n, 1e-3 * a.v_n) << "c = " << c;
    EXPECT_NEAR(a.F_peak, b.F_peak, 0.01 * a.F_peak) << "c = " << c;
    EXPECT_NEAR(a.impulse, b.impulse, 0.01 * a.impulse) << "c = " << c;
    if (c > 0.0) {
      std::printf("damped c = %.1f s/m: F_peak %.6g N (Simbody) %.6g N (CVODE), impulse %.6g / %.6g N*s\n", c, a.F_peak,
                  b.F_peak, a.impulse, b.impulse);
    }
  }
}

// A contact still open at the end: the arm's path ends 1 cm inside a soft
// sphere (1e4 N/m), so the wrist rests pressed against it. The run ends with
// contact_open_at_end carrying the impulse so far, which the slowly varying
// recorded force confirms (trapezoid over the 1 kHz rows).
TEST(ContactEvents, OpenAtEndCarriesTheImpulseSoFar) {
  const LwrParameters& p = test::defaultParams();
  Scenario sc = impactScenario(1e4);
  sc.obstacle.center += Vec3(0.0, 0.15 - 0.1 - 0.01, 0.0);
  sc.trajectory.rest_after = 0.2;
  const RunResult r = simulateRun(sc, p, p);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const RunEvent* open = nullptr;
  for (const RunEvent& e : r.events)
    if (e.kind == "contact_open_at_end") open = &e;
  ASSERT_NE(open, nullptr);
  EXPECT_NEAR(open->t_s, sc.totalDuration(), 1e-9);
  // Its last onset, and no loss after it.
  double t_on = -1.0, t_loss = -1.0;
  for (const RunEvent& e : r.events) {
    if (e.index == open->index && e.kind == "contact_onset") t_on = e.t_s;
    if (e.index == open->index && e.kind == "contact_loss") t_loss = e.t_s;
  }
  ASSERT_GE(t_on, 0.0);
  EXPECT_LT(t_loss, t_on);
  ASSERT_LT(t_on, sc.totalDuration() - 0.1) << "a long contact";
  const std::size_t l = static_cast<std::size_t>(open->index - 1);
  double J = 0.0;  // the row before the onset has F = 0
  for (std::size_t k = 0; k + 1 < r.numTicks(); ++k)
    if (r.t[k + 1] > t_on)
      J += 0.5 * (r.t[k + 1] - r.t[k]) * (r.contact_force[k][l].norm() + r.contact_force[k + 1][l].norm());
  std::printf("open at end: impulse %.6f N*s, trapezoid of the rows %.6f N*s\n", open->value, J);
  EXPECT_GT(open->value, 0.1);
  EXPECT_NEAR(open->value / J, 1.0, 0.01);
}

}  // namespace
}  // namespace lwr
