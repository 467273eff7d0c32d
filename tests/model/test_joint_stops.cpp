// The joint end stops (model/joint_stops.h): the torque law (zero inside the
// limits, continuous at them, never pulling, the spring-damper beyond the
// damping ramp), energy conservation of the plant through an undamped stop
// with the stop's potential, dissipation with damping, and the overshoot of
// an undamped stop against its closed form v sqrt(I/k).
#include <gtest/gtest.h>

#include "model/joint_stops.h"
// Eigen side after Simbody (docs/design.md sec. 9.3).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/crba.h"
#include "model/rigid_body_model.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

PlantConfig stopConfig(double k, double d, double ramp) {
  PlantConfig c;
  c.joint_stops = true;
  c.stop_stiffness = k;
  c.stop_damping = d;
  c.stop_damping_ramp = ramp;
  return c;
}

TEST(JointStopLaw, ZeroInsideContinuousAtTheLimitsAndNeverPulling) {
  const PlantConfig c = stopConfig(1e5, 50.0, 1e-3);
  const double lo = -2.0, hi = 2.5;
  for (double qd : {-3.0, -0.1, 0.0, 0.1, 3.0}) {
    for (double q : {lo, -1.0, 0.0, 1.0, hi}) EXPECT_EQ(endStopTorque(c, q, qd, lo, hi), 0.0) << q << " " << qd;
    // Continuity: |τ| <= (k + d |q̇| / e_r) e just beyond either limit.
    const double slope = c.stop_stiffness + c.stop_damping * std::abs(qd) / c.stop_damping_ramp;
    for (double e : {1e-12, 1e-9, 1e-6}) {
      const double q_hi = hi + e, q_lo = lo - e;  // depths as represented: q_hi - hi, lo - q_lo
      EXPECT_LE(std::abs(endStopTorque(c, q_hi, qd, lo, hi)), slope * (q_hi - hi) * (1 + 1e-12));
      EXPECT_LE(std::abs(endStopTorque(c, q_lo, qd, lo, hi)), slope * (lo - q_lo) * (1 + 1e-12));
    }
    // Sign: the upper stop pushes down, the lower up, or not at all (never pulls).
    for (double e : {1e-4, 1e-3, 1e-2, 0.1}) {
      EXPECT_LE(endStopTorque(c, hi + e, qd, lo, hi), 0.0);
      EXPECT_GE(endStopTorque(c, lo - e, qd, lo, hi), 0.0);
    }
  }
  // Beyond the ramp: the linear spring-damper, mirrored at the lower limit
  // (to the roundoff of the depth q - q_max, about 1e-16 rad here).
  const double e = 0.01, qd = 0.5;
  EXPECT_NEAR(endStopTorque(c, hi + e, qd, lo, hi), -(1e5 * e + 50.0 * qd), 1e-9);
  EXPECT_NEAR(endStopTorque(c, lo - e, -qd, lo, hi), 1e5 * e + 50.0 * qd, 1e-9);
  EXPECT_NEAR(endStopTorque(c, hi + e, 0.0, lo, hi), -1e5 * e, 1e-9);
  // Leaving fast: the damping would pull; the stop gives 0 instead.
  EXPECT_EQ(endStopTorque(c, hi + e, -100.0, lo, hi), 0.0);
  EXPECT_EQ(endStopTorque(c, lo - e, 100.0, lo, hi), 0.0);
  // Inside the ramp the damping grows linearly with the depth.
  EXPECT_NEAR(endStopTorque(c, hi + 0.5e-3, qd, lo, hi), -(1e5 * 0.5e-3 + 50.0 * 0.5 * qd), 1e-9);
  EXPECT_NEAR(endStopPotential(c, hi + e, lo, hi), 0.5 * 1e5 * e * e, 1e-12);
  EXPECT_NEAR(endStopPotential(c, lo - e, lo, hi), 0.5 * 1e5 * e * e, 1e-12);
  EXPECT_EQ(endStopPotential(c, 0.3, lo, hi), 0.0);
}

struct StopRun {
  double max_depth = 0.0;     // largest q - q_max of the joint (rad)
  double energy_drift = 0.0;  // largest |E - E0| / T0, T0 the kinetic energy at the start
  double energy_rise = 0.0;   // largest E(t) - min over earlier E (J), 0 if E never rises
  double I_eff = 0.0;         // 1 / (M⁻¹)_jj at the start (kg·m²)
};

// Joint j starts 1 mrad below its upper limit at speed v, every other joint
// at rest and no torque; the plant (gravity, rotors, the stops) is
// integrated tightly for 5 ms through the stop.
StopRun runIntoStop(int j, double v, const PlantConfig& stop) {
  const LwrParameters& p = test::defaultParams();
  SimbodyPlant plant(p);
  JointStops stops(plant, p, stop);
  plant.addBodyForceSource(&stops);
  SimTK::State s = plant.initialize();
  Vec7 q = 0.5 * (p.q_min_rad + p.q_max_rad), qd = Vec7::Zero();
  q[j] = p.q_max_rad[j] - 1e-3;
  qd[j] = v;
  plant.setJointState(s, q, qd);
  StopRun out;
  Data d;
  const Model model = buildModel(p);
  out.I_eff = 1.0 / crba(model, d, q).inverse()(j, j);
  SimTK::RungeKuttaMersonIntegrator integ(plant.system());
  integ.setAccuracy(1e-10);
  integ.setMaximumStepSize(1e-5);
  integ.setReturnEveryInternalStep(true);
  integ.initialize(s);
  const auto energy = [&](const SimTK::State& st) {
    plant.system().realize(st, SimTK::Stage::Velocity);
    return plant.kineticEnergy(st) + plant.potentialEnergy(st);
  };
  const double E0 = energy(integ.getState());
  const double T0 = plant.kineticEnergy(integ.getState());
  double E_min = E0;
  while (integ.getTime() < 5e-3) {
    integ.stepTo(5e-3);
    const SimTK::State& st = integ.getState();
    const double E = energy(st);
    out.max_depth = std::max(out.max_depth, plant.jointQ(st)[j] - p.q_max_rad[j]);
    out.energy_drift = std::max(out.energy_drift, std::abs(E - E0) / T0);
    out.energy_rise = std::max(out.energy_rise, E - E_min);
    E_min = std::min(E_min, E);
  }
  return out;
}

TEST(JointStopPlant, UndampedStopConservesEnergyAndOvershootsAsItsClosedForm) {
  for (int j : {0, 3, 6}) {
    const double v = test::defaultParams().qd_max_rad_per_s[j];
    const StopRun r = runIntoStop(j, v, stopConfig(1e5, 0.0, 1e-3));
    // ½ I v² = ½ k e²: e = v sqrt(I/k), gravity and the coupling to the other
    // joints (which move freely, hence I = 1/(M⁻¹)_jj) change it a little.
    const double e_closed = v * std::sqrt(r.I_eff / 1e5);
    std::printf(
        "joint %d at %.2f rad/s into an undamped 1e5 N*m/rad stop: overshoot %.3f mrad (closed form %.3f), "
        "energy drift %.1e of the kinetic energy\n",
        j + 1, v, 1e3 * r.max_depth, 1e3 * e_closed, r.energy_drift);
    EXPECT_NEAR(r.max_depth / e_closed, 1.0, 0.05) << "joint " << j + 1 << " closed form " << e_closed;
    EXPECT_LT(r.energy_drift, 1e-7) << "joint " << j + 1;
  }
}

TEST(JointStopPlant, DampedStopOnlyDissipates) {
  const StopRun undamped = runIntoStop(6, 3.0, stopConfig(1e5, 0.0, 1e-3));
  const StopRun damped = runIntoStop(6, 3.0, stopConfig(1e5, 50.0, 1e-3));
  std::printf("joint 7 at 3 rad/s: overshoot %.3f mrad undamped, %.3f mrad with the default damping 50 N*m*s/rad\n",
              1e3 * undamped.max_depth, 1e3 * damped.max_depth);
  EXPECT_LT(damped.max_depth, undamped.max_depth);
  EXPECT_LT(damped.energy_rise, 1e-9);   // J: the energy never rises (integrator roundoff aside)
  EXPECT_GT(damped.energy_drift, 0.05);  // and the stop took a good part of it
}

}  // namespace
}  // namespace lwr
