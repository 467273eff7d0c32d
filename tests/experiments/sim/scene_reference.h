#pragma once
// Shared references of the scene tests (test_simulator, test_cvode_integrator):
// the peak contact force of a run, and, for event localisation, one control
// interval re-integrated from a recorded row with a tight Runge-Kutta-Merson
// and a link's signed gap bisected on it (independent of the integrator that
// made the run).
#include <gtest/gtest.h>

#include <algorithm>

#include "analysis/run_result.h"
#include "contact/obstacle_contact.h"
#include "experiments/scenario/scenario.h"
#include "model/simbody_plant.h"
#include "tests/test_util.h"

namespace lwr {

// Largest |total contact force| over the recorded ticks.
inline double peakForce(const RunResult& r) {
  double peak = 0.0;
  for (const Vec3& f : r.contact_force_total) peak = std::max(peak, f.norm());
  return peak;
}

// Re-integrates one control interval from the recorded row k (state and held
// torque) with a tight integrator and bisects link j's gap on it (to 1e-8 s).
inline double bisectContactTime(const Scenario& sc, const RunResult& run, std::size_t k, int j) {
  const LwrParameters& p = test::defaultParams();
  SimbodyPlant plant(p);
  ObstacleContact contact(plant, p, sc.obstacle);
  plant.addBodyForceSource(&contact);
  const SimTK::State s0 = plant.initialize();
  auto gapAt = [&](double dt) {
    SimTK::State s = s0;
    s.setTime(run.t[k]);
    plant.setJointState(s, run.q[k], run.qd[k]);
    plant.setJointTorques(s, run.tau[k]);
    SimTK::RungeKuttaMersonIntegrator integ(plant.system());
    integ.setAccuracy(1e-12);
    integ.initialize(s);
    // stepTo returns at the start of the interval and at other significant
    // points: loop until the target time.
    while (integ.getTime() < run.t[k] + dt) integ.stepTo(run.t[k] + dt);
    plant.system().realize(integ.getState(), SimTK::Stage::Position);
    return contact.gap(integ.getState(), j);
  };
  double lo = 0.0, hi = run.t[k + 1] - run.t[k];
  const bool neg_lo = gapAt(lo) < 0.0;
  EXPECT_NE(neg_lo, gapAt(hi) < 0.0) << "no sign change of link " << j + 1 << "'s gap in interval " << k;
  while (hi - lo > 1e-8) {
    const double mid = 0.5 * (lo + hi);
    ((gapAt(mid) < 0.0) == neg_lo ? lo : hi) = mid;
  }
  return run.t[k] + 0.5 * (lo + hi);
}

}  // namespace lwr
