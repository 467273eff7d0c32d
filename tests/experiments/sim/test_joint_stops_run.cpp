// The joint end stops in the closed loop (docs/simulation.md, "Joint end
// stops"): the paper's path of test 1 without the obstacle, from the earlier
// default start pose (tool yaw 0, joint 7 at 134°), turns joint 7 past its
// +170° limit, so with plant.joint_stops the stop catches it. The
// controller does not model the stop: its momentum observer sees the stop
// torque as an external torque, so r tracks τ_stop through the observer's
// first-order dynamics ṙ = K_I (τ_ext - r) (eq. 7), computed here from the
// recorded τ_stop alone. And both integration paths locate the same stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "experiments/sim/simulator.h"
#include "model/crba.h"
#include "model/rigid_body_model.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

constexpr int kJ = 6;  // joint 7

Scenario stopScenario() {
  Scenario sc;  // the paper's path (test 1: no relax, no abort)
  // The start pose of the earlier default scene (docs/simulation.md, "Scene",
  // "Why the yaw"): along the line joint 7 turns from 2.35 rad past 2.97 rad.
  sc.trajectory.q_initial << -0.543, -0.9413, -0.3881, 0.7153, 0.3113, -1.5245, 2.3474;
  sc.obstacle.enabled = false;
  sc.plant.joint_stops = true;
  return sc;
}

std::vector<RunEvent> eventsOf(const RunResult& r, const std::string& kind) {
  std::vector<RunEvent> out;
  for (const RunEvent& e : r.events)
    if (e.kind == kind) out.push_back(e);
  return out;
}

TEST(JointStopsRun, ObserverSeesTheStopAsAnExternalTorque) {
  Scenario sc = stopScenario();
  sc.plant.stop_damping = 300.0;  // well damped: the joint stays pressed into its stop
  sc.trajectory.rest_after = 0.3;
  const LwrParameters& p = test::defaultParams();
  const RunResult r = simulateRun(sc, p, p);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const std::vector<RunEvent> onsets = eventsOf(r, "stop_onset");
  ASSERT_FALSE(onsets.empty());
  EXPECT_EQ(onsets.front().index, kJ + 1);
  // Located where q crosses q_max, to the joint speed (about 4 rad/s) times
  // the localisation window (integrator.event_localization, 1e-5 s).
  EXPECT_NEAR(onsets.front().value, p.q_max_rad[kJ], 4.5 * sc.integrator.event_localization);
  const std::vector<RunEvent> losses = eventsOf(r, "stop_loss");
  ASSERT_EQ(losses.size() + 1, onsets.size()) << "the joint ends in its stop";
  // The observer's filter (exact discretisation, docs/options.md observer.filter)
  // of the tick-mean stop torque, from rest.
  const double dt = sc.controlPeriod(), a = 1.0 - std::exp(-sc.observer.K_I[kJ] * dt);
  std::vector<double> y(r.numTicks(), 0.0);
  for (std::size_t k = 0; k + 1 < r.numTicks(); ++k)
    y[k + 1] = y[k] + a * (0.5 * (r.tau_stop[k][kJ] + r.tau_stop[k + 1][kJ]) - y[k]);
  // Once the joint rests against its stop (0.1 s after the last onset: the
  // bounces, which the 1 kHz rows alias, have decayed e^-10 in the filter).
  const double t_from = onsets.back().t_s + 0.1;
  double worst = 0.0, worst_other = 0.0, tau_min = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < r.numTicks(); ++k) {
    if (r.t[k] < t_from) continue;
    ++n;
    worst = std::max(worst, std::abs(r.r[k][kJ] - y[k]));
    tau_min = std::min(tau_min, r.tau_stop[k][kJ]);
    for (int j = 0; j < kJ; ++j) worst_other = std::max(worst_other, std::abs(r.r[k][j]));
  }
  std::printf(
      "%zu ticks in the stop: stop torque down to %.3f N*m, max |r7 - filtered tau_stop| %.2e N*m, "
      "other joints' max |r| %.2e N*m\n",
      n, tau_min, worst, worst_other);
  ASSERT_GT(n, 200u);
  EXPECT_LT(tau_min, -1.0);           // the stop holds the joint against the controller
  EXPECT_LT(worst, 0.01 * -tau_min);  // r7 is the filtered stop torque
  EXPECT_LT(worst_other, 0.02 * -tau_min);
}

TEST(JointStopsRun, StopBoundsTheOvershootAndBothPathsLocateIt) {
  const LwrParameters& p = test::defaultParams();
  Scenario sc = stopScenario();
  sc.integrator.accuracy = 1e-7;
  const RunResult a = simulateRun(sc, p, p);
  sc.integrator.kind = "cvode";
  const RunResult b = simulateRun(sc, p, p);
  ASSERT_TRUE(a.status.ok()) << a.status.text();
  ASSERT_TRUE(b.status.ok()) << b.status.text();
  const std::vector<RunEvent> on_a = eventsOf(a, "stop_onset"), on_b = eventsOf(b, "stop_onset");
  const std::vector<RunEvent> off_a = eventsOf(a, "stop_loss"), off_b = eventsOf(b, "stop_loss");
  ASSERT_FALSE(on_a.empty());
  ASSERT_FALSE(on_b.empty());
  ASSERT_FALSE(off_a.empty());
  ASSERT_FALSE(off_b.empty());
  // The first stop contact: same joint, same times, same largest torque.
  EXPECT_EQ(on_a[0].index, kJ + 1);
  EXPECT_EQ(on_b[0].index, kJ + 1);
  EXPECT_NEAR(on_a[0].t_s, on_b[0].t_s, 2e-5);
  EXPECT_NEAR(off_a[0].t_s, off_b[0].t_s, 2e-5);
  EXPECT_NEAR(off_a[0].value, off_b[0].value, 0.02 * off_a[0].value);
  // Closed-form bound of the first hit: entering at speed v with effective
  // inertia I = 1/(M⁻¹)_77, an undamped stop peaks at sqrt(k I) v; the
  // damper adds at most d v, the controller's held torque at most τ_max.
  std::size_t k = 0;
  while (k + 1 < a.numTicks() && a.t[k + 1] <= on_a[0].t_s) ++k;
  const Model model = buildModel(p);
  Data d;
  const double I = 1.0 / crba(model, d, a.q[k]).inverse()(kJ, kJ);
  double v = 0.0;  // the speed at the onset is at most the largest row speed before it, plus one tick's push
  for (std::size_t i = 0; i <= k + 1; ++i) v = std::max(v, std::abs(a.qd[i][kJ]));
  const double k_s = sc.plant.stop_stiffness,
               bound = (std::sqrt(k_s * I) + sc.plant.stop_damping) * v + p.tau_max_Nm[kJ];
  double depth = 0.0;
  for (std::size_t i = 0; i < a.numTicks(); ++i) depth = std::max(depth, a.q[i][kJ] - p.q_max_rad[kJ]);
  std::printf(
      "first hit at %.3f rad/s, I %.4f kg*m^2: largest stop torque %.1f N*m (bound %.1f), largest recorded "
      "depth %.2f mrad (undamped closed form v sqrt(I/k) %.2f mrad)\n",
      v, I, off_a[0].value, bound, 1e3 * depth, 1e3 * v * std::sqrt(I / k_s));
  EXPECT_GT(off_a[0].value, 0.3 * std::sqrt(k_s * I) * v);
  EXPECT_LT(off_a[0].value, bound);
  EXPECT_LT(depth, v * std::sqrt(I / k_s) + p.tau_max_Nm[kJ] / k_s);
}

}  // namespace
}  // namespace lwr
