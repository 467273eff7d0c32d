// The simulated scene against independent predictions: the closed loop of
// eq. (22), event localisation against bisection, energy conservation of the
// plant with contact, and the contact torque τ_K against the Eigen kernels.
#include <gtest/gtest.h>

#include "contact/obstacle_contact.h"
#include "experiments/sim/simulator.h"
// Eigen side.
#include <cmath>
#include <cstdio>

#include "model/jacobian.h"
#include "model/kinematics.h"
#include "tests/experiments/sim/scene_reference.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

Vec7 testStart() { return test::sceneTestStart(); }

Scenario baseScenario() {
  Scenario sc;
  sc.trajectory.q_initial = testStart();
  sc.obstacle.center = Vec3(0.35, -0.09, 0.60);
  // This start pose runs joint 7 past its limit along the line; the tests
  // here are about the contact and the integration, so without the end
  // stops (tests/experiments/sim/test_joint_stops_run.cpp tests those).
  sc.plant.joint_stops = false;
  return sc;
}

// e(t) of ë + K_D ė + K_P e = 0 with e(0) = e0, ė(0) = 0 (underdamped here).
double closedLoopError(double Kp, double Kd, double t) {
  const double wn = std::sqrt(Kp), zeta = Kd / (2 * wn), wd = wn * std::sqrt(1 - zeta * zeta);
  return std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
}

// Largest deviation of the task error from eq. (22)'s solution while the
// reference rests, relative to |e(0)|.
double decayDeviation(double rate_Hz) {
  Scenario sc = baseScenario();
  sc.obstacle.enabled = false;
  sc.trajectory.rest_before = 0.6;
  sc.control.rate = rate_Hz;
  sc.trajectory.start_offset = Vec3(0.01, -0.008, 0.005);
  const LwrParameters& p = test::defaultParams();
  const RunResult r = simulateRun(sc, p, p);
  EXPECT_TRUE(r.status.ok()) << r.status.text();
  double worst = 0.0;
  for (std::size_t k = 0; k < r.numTicks() && r.t[k] <= sc.trajectory.rest_before; ++k) {
    const Vec3 predicted = sc.trajectory.start_offset * closedLoopError(sc.control.Kp, sc.control.Kd, r.t[k]);
    worst = std::max(worst, (r.e_pos[k] - predicted).norm());
    worst = std::max(worst, r.e_ori[k].norm());  // stays zero
  }
  return worst / sc.trajectory.start_offset.norm();
}

TEST(Simulator, TaskErrorDecaysAsEq22Predicts) {
  const double dev1k = decayDeviation(1000.0);
  const double dev2k = decayDeviation(2000.0);
  std::printf("deviation from eq. (22), relative to |e(0)|: 1 kHz %.3e, 2 kHz %.3e\n", dev1k, dev2k);
  EXPECT_LE(dev1k, 0.02);
  EXPECT_LE(dev2k, 0.5 * dev1k) << "1 kHz: " << dev1k << ", 2 kHz: " << dev2k;
}

TEST(Simulator, TracksTheLineWithoutObstacle) {
  Scenario sc = baseScenario();
  sc.obstacle.enabled = false;
  const LwrParameters& p = test::defaultParams();
  const RunResult r = simulateRun(sc, p, p);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  ASSERT_EQ(r.numTicks(), 1101u);
  EXPECT_NEAR(r.t.back(), 1.1, 1e-12);
  double worst = 0.0;
  for (const Vec3& e : r.e_pos) worst = std::max(worst, e.norm());
  EXPECT_LT(worst, 1e-3);  // the ZOH discretisation only
  // The reference ends L along the direction.
  EXPECT_NEAR((r.x_d.back().head<3>() - r.x_d.front().head<3>()).norm(), sc.trajectory.length, 1e-12);
}

class SceneWithContact : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario = new Scenario(baseScenario());
    run = new RunResult(simulateRun(*scenario, test::defaultParams(), test::defaultParams()));
  }
  static void TearDownTestSuite() {
    delete run;
    delete scenario;
  }
  static Scenario* scenario;
  static RunResult* run;
};
Scenario* SceneWithContact::scenario = nullptr;
RunResult* SceneWithContact::run = nullptr;

TEST_F(SceneWithContact, HitsTheSphere) {
  ASSERT_TRUE(run->status.ok()) << run->status.text();
  double peak = 0.0;
  for (const Vec3& f : run->contact_force_total) peak = std::max(peak, f.norm());
  EXPECT_GT(peak, 10.0);
  EXPECT_GE(run->events.size(), 2u);
}

// τ_K recorded from Simbody's Jacobian transpose equals Σ J_pᵀ F from the Eigen kernels.
TEST_F(SceneWithContact, ContactTorqueEqualsJacobianTransposeForce) {
  const Model model = buildModel(test::defaultParams());
  Data data;
  int checked = 0;
  for (std::size_t k = 0; k < run->numTicks(); ++k) {
    forwardKinematics(model, data, run->q[k]);
    Vec7 tau = Vec7::Zero();
    for (int j = 0; j < kNumJoints; ++j)
      if (run->penetration[k][j] > 0.0)
        tau += linkPointJacobian(data, j, run->contact_point[k][j]).transpose() * run->contact_force[k][j];
    if (tau.isZero()) continue;
    ++checked;
    ASSERT_TRUE(test::nearNormwise(run->tau_ext[k], tau, 1e-9)) << "tick " << k;
  }
  EXPECT_GT(checked, 10);
}

// The default accuracy resolves the contact: forces agree with a run at 10×
// tighter accuracy to 1 % of the peak, at every tick.
TEST_F(SceneWithContact, ContactForcesConvergedAtDefaultAccuracy) {
  Scenario tight = *scenario;
  tight.integrator.accuracy = scenario->integrator.accuracy / 10;
  const RunResult ref = simulateRun(tight, test::defaultParams(), test::defaultParams());
  ASSERT_EQ(ref.numTicks(), run->numTicks());
  const double peak = peakForce(ref);
  double worst = 0.0;
  for (std::size_t k = 0; k < ref.numTicks(); ++k)
    worst = std::max(worst, (run->contact_force_total[k] - ref.contact_force_total[k]).norm());
  std::printf("peak %.2f N; largest force difference to the 10x tighter run %.3e N\n", peak, worst);
  EXPECT_LE(worst, 0.01 * peak) << "peak " << peak << " N";
  EXPECT_NEAR(peakForce(*run), peak, 0.01 * peak);
}

// Every selectable integrator runs the scene and agrees on the peak force.
TEST_F(SceneWithContact, EveryIntegratorAgreesOnThePeakForce) {
  const double peak = peakForce(*run);
  for (const char* method : {"rk3", "verlet", "cpodes", "cvode", "cvode-adams"}) {
    Scenario sc = *scenario;
    sc.integrator.kind = method;
    // CVODE's error per tolerance is larger here (restarted at order 1 every
    // tick; see the integrator study in docs/simulation.md): 1e-5 gives 2.5 %.
    if (sc.integrator.kind.rfind("cvode", 0) == 0) sc.integrator.accuracy = 1e-7;
    const RunResult r = simulateRun(sc, test::defaultParams(), test::defaultParams());
    ASSERT_TRUE(r.status.ok()) << r.status.text() << method;
    EXPECT_NEAR(peakForce(r), peak, 0.02 * peak) << method;
  }
  Scenario sc = *scenario;
  sc.integrator.kind = "euler";
  EXPECT_THROW(simulateRun(sc, test::defaultParams(), test::defaultParams()), std::invalid_argument);
}

TEST_F(SceneWithContact, EventTimesMatchBisection) {
  ASSERT_FALSE(run->events.empty());
  const double dt = scenario->controlPeriod();
  for (const RunEvent& e : run->events) {
    if (e.kind != "contact_onset" && e.kind != "contact_loss") continue;  // mode changes are tick-aligned
    const std::size_t k = static_cast<std::size_t>(std::floor(e.t_s / dt));
    ASSERT_LT(k + 1, run->numTicks());
    const double t_bisect = bisectContactTime(*scenario, *run, k, e.index - 1);
    std::printf("%s of link %d: event %.7f s, bisection %.7f s\n", e.kind.c_str(), e.index, e.t_s, t_bisect);
    EXPECT_NEAR(e.t_s, t_bisect, 1e-5) << e.kind << " of link " << e.index;
  }
}

// With no controller torques, E = T (rotors included) + U_gravity + Σ k δⁿ⁺¹/(n+1)
// is conserved. The sphere is placed on the path of link 4 of a free fall.
double energyDrift(bool with_sphere, double* max_penetration) {
  const LwrParameters& p = test::defaultParams();
  Vec7 q0;
  q0 << 0.2, -0.5, 0.1, 1.2, -0.3, -0.6, 0.4;
  ObstacleConfig sphere;
  {  // Link 4's capsule middle 0.25 s into a free fall, and where it is heading.
    SimbodyPlant free(p);
    SimTK::State s = free.initialize();
    free.setJointState(s, q0, Vec7::Zero());
    SimTK::RungeKuttaMersonIntegrator integ(free.system());
    integ.setAccuracy(1e-8);
    integ.initialize(s);
    while (integ.getTime() < 0.25) integ.stepTo(0.25);
    const SimTK::State& st = integ.getState();
    free.system().realize(st, SimTK::Stage::Velocity);
    const SimTK::Vec3 mid(0.0, 0.0, 0.1);  // on link 4's axis, 0.1 m from the elbow
    const SimTK::Vec3 pm = free.link(3).findStationLocationInGround(st, mid);
    const SimTK::Vec3 vm = free.link(3).findStationVelocityInGround(st, mid);
    const Vec3 pos(pm[0], pm[1], pm[2]), vel(vm[0], vm[1], vm[2]);
    sphere.center = pos + vel.normalized() * (sphere.radius + 0.07 - 0.004);
  }
  SimbodyPlant plant(p);
  ObstacleContact contact(plant, p, sphere);
  if (with_sphere) plant.addBodyForceSource(&contact);
  SimTK::State s = plant.initialize();
  plant.setJointState(s, q0, Vec7::Zero());
  SimTK::RungeKuttaMersonIntegrator integ(plant.system());
  integ.setAccuracy(1e-8);
  integ.setMaximumStepSize(1e-3);
  integ.initialize(s);
  auto energy = [&](const SimTK::State& st) {
    plant.system().realize(st, SimTK::Stage::Dynamics);
    return plant.kineticEnergy(st) + plant.potentialEnergy(st);
  };
  const double E0 = energy(integ.getState());
  double max_dev = 0.0, max_abs = std::abs(E0);
  *max_penetration = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    while (integ.getTime() < k * 1e-3) integ.stepTo(k * 1e-3);
    const double E = energy(integ.getState());
    max_dev = std::max(max_dev, std::abs(E - E0));
    max_abs = std::max(max_abs, std::abs(E));
    *max_penetration = std::max(*max_penetration, -contact.gap(integ.getState(), 3));
  }
  return max_dev / max_abs;
}

TEST(PlantEnergy, ConservedWithoutAndWithAContactBounce) {
  double pen = 0.0;
  const double free_fall = energyDrift(false, &pen), bounce = energyDrift(true, &pen);
  std::printf("relative energy drift over 1 s: free %.2e, with bounce %.2e (max penetration %.2f mm)\n", free_fall,
              bounce, 1e3 * pen);
  EXPECT_LE(free_fall, 1e-6);
  EXPECT_LE(bounce, 1e-6);
  EXPECT_GT(pen, 1e-3) << "the arm must actually hit the sphere";
}

}  // namespace
}  // namespace lwr
