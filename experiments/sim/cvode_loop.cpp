// The plant integrated by SUNDIALS CVODE instead of a Simbody integrator:
// y = (q, q̇) of the joints and of the body regions' point masses, y' from Simbody's realize(Acceleration) (the
// implicit-armature plant, so q̈ = (M + B)⁻¹(τ + τ_K − Cq̇ − g − f) with every
// term from Simbody), the plant's events as root functions (the links'
// signed gaps, the joints' stop margins: experiments/sim/plant_events.h),
// and a re-initialisation at every controller tick, where the held torque
// jumps. The ticks themselves run controllerTick() as the
// periodic handler does on the Simbody path, so the record is the same.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "experiments/sim/cvode_solver.h"
#include "experiments/sim/integrator_choice.h"
#include "experiments/sim/plant_events.h"
#include "experiments/sim/run_context.h"
#include "experiments/sim/run_failure.h"

namespace lwr {
namespace {

// The roots are the witnesses of experiments/sim/plant_events.h with their
// hysteresis: each root toggles a link's contact (or a joint's stop) and
// restarts CVODE, so every root function starts a distance from zero, and a
// stiff contact that chatters within roundoff of gap = 0 cannot stop CVODE
// ("root found at and very near t") or be found twice.

// The plant as CVODE sees it: y = (q, u), its right-hand side and the
// contact roots, evaluated in the run's one State.
class CvodePlant {
 public:
  CvodePlant(RunContext& c, SimTK::State& s)
      : c_(c), s_(s), sys_(c.plant.system()), nq_(s.getNQ()), nu_(s.getNU()) {
    // The joints' (q, u), then three (q, u) per point mass (body regions,
    // MobilizedBody::Translation: q̇ = u); constrained rotor bodies are refused.
    const int expected = kNumJoints + 3 * c.plant.numPointMasses();
    if (s.getNY() != nq_ + nu_ || nq_ != expected || nu_ != expected)
      throw std::logic_error("cvode: the plant's state is not (q, u) of the 7 joints and the point masses (rotor bodies?)");
  }
  int size() const { return nq_ + nu_; }
  int numRoots() const { return c_.events->numWitnesses(); }

  void load(double t, const double* y) {
    s_.setTime(t);
    SimTK::Vector& q = s_.updQ();
    for (int i = 0; i < nq_; ++i) q[i] = y[i];
    SimTK::Vector& u = s_.updU();
    for (int i = 0; i < nu_; ++i) u[i] = y[nq_ + i];
  }
  const SimTK::State& state() const { return s_; }
  void store(double* y) const {
    for (int i = 0; i < nq_; ++i) y[i] = s_.getQ()[i];
    for (int i = 0; i < nu_; ++i) y[nq_ + i] = s_.getU()[i];
  }
  int rhs(double t, const double* y, double* ydot) {
    try {
      load(t, y);
      sys_.realize(s_, SimTK::Stage::Acceleration);
    } catch (const std::exception& e) {
      callback_error = e.what();
      return -1;
    }
    const SimTK::Vector& qdot = s_.getQDot();
    const SimTK::Vector& udot = s_.getUDot();
    for (int i = 0; i < nq_; ++i) ydot[i] = qdot[i];
    for (int i = 0; i < nu_; ++i) ydot[nq_ + i] = udot[i];
    return 0;
  }
  int roots(double t, const double* y, double* g) {
    try {
      load(t, y);
      sys_.realize(s_, SimTK::Stage::Position);
      for (int j = 0; j < numRoots(); ++j) g[j] = c_.events->witness(s_, j, true);
    } catch (const std::exception& e) {
      callback_error = e.what();
      return -1;
    }
    return 0;
  }
  std::string callback_error;  // the exception a callback swallowed (CVODE only sees -1)

 private:
  RunContext& c_;
  SimTK::State& s_;
  const SimTK::MultibodySystem& sys_;
  int nq_, nu_;
};

// Integrates [t_k, t_{k+1}] one CVODE step at a time (each accepted step
// is sampled for the plant's events), stopping at every root to log it and
// restart, and leaves the state at t_{k+1} in `y`.
void integrateTick(CvodeSolver& solver, CvodePlant& plant, RunContext& c, long k, double dt, std::vector<double>& y) {
  plant.store(y.data());
  const double t1 = static_cast<double>(k + 1) * dt;
  // The held torque jumped at t_k: restart at order 1. Half the step CVODE
  // would have tried next is a good first step for it (measured on the
  // scene: 10-40 % fewer right-hand sides than CVODE's own estimate).
  solver.reinitialize(static_cast<double>(k) * dt, y.data(), k > 0 ? std::min(dt, 0.5 * solver.nextStep()) : 0.0);
  // The step budget of the period (integrator.max_steps_per_tick; CVODE's own
  // limit per call is the same number, so no call can overrun it by much).
  const long budget = c.sc.integrator.max_steps_per_tick, steps0 = solver.counters().steps;
  auto overBudget = [&] { return solver.counters().steps - steps0 >= budget; };
  for (;;) {
    // One step at a time only while something is sampled (sample() is a
    // no-op otherwise): CV_ONE_STEP's steps differ in the last bits from
    // CV_NORMAL's (measured), and runs without contact stay as they were.
    CvodeSolver::Result r;
    try {
      if (c.events->sampling()) {
        r = solver.step(t1, y.data());
      } else {
        r = solver.advance(t1, y.data());
        r.reached_stop = !r.root;
      }
    } catch (const std::runtime_error&) {
      if (overBudget()) throw std::runtime_error(stepBudgetReason(budget, static_cast<double>(k) * dt, solver.currentTime()));
      throw;
    }
    if (overBudget() && !(r.reached_stop && !r.root))
      throw std::runtime_error(stepBudgetReason(budget, static_cast<double>(k) * dt, r.t));
    plant.load(r.t, y.data());
    if (!r.root) {
      c.events->sample(plant.state());
      if (r.reached_stop) break;
      continue;
    }
    for (int j = 0; j < plant.numRoots(); ++j)
      if (r.roots_found[j] != 0) c.events->crossed(plant.state(), j);
    c.events->sample(plant.state());
    solver.invalidateJacobian();  // a contact's or a stop's stiffness entered or left the Jacobian
    // The root functions changed with the toggle, and the force law has
    // a kink here: restart at the root.
    solver.reinitialize(r.t, y.data());
    if (r.t >= t1) break;
  }
  plant.load(t1, y.data());
}

}  // namespace

void integrateWithCvode(RunContext& c, SimulationStats* stats) {
  SimTK::State s = initialState(c);
  c.events->start(s);
  controllerTick(c, s);  // tick 0
  CvodePlant plant(c, s);
  const Scenario& sc = c.sc;
  const double dt = sc.controlPeriod();
  CvodeOptions options;
  options.method = cvodeMethod(sc.integrator);
  options.rel_tol = sc.integrator.accuracy;
  options.abs_tol = sc.integrator.abs_tolerance > 0.0 ? sc.integrator.abs_tolerance : sc.integrator.accuracy;
  options.max_step = maxStep(sc.integrator, dt);
  options.max_steps = sc.integrator.max_steps_per_tick;
  CvodeSolver solver(
      plant.size(), plant.numRoots(), options,
      [&](double t, const double* y, double* ydot) { return plant.rhs(t, y, ydot); },
      [&](double t, const double* y, double* g) { return plant.roots(t, y, g); });

  std::vector<double> y(static_cast<std::size_t>(plant.size()));
  const long last_tick = std::lround(sc.totalDuration() / dt);
  try {
    for (long k = c.last_tick; k < last_tick && c.failure.empty(); ++k) {
      integrateTick(solver, plant, c, k, dt, y);
      controllerTick(c, s);
    }
  } catch (const std::exception& e) {
    const std::string& detail = plant.callback_error;
    c.failure = std::string("integrator: ") + e.what() + (detail.empty() ? "" : " (" + detail + ")");
  }
  c.events->finish(static_cast<double>(c.last_tick) * dt);
  if (stats) {
    const CvodeCounters counters = solver.counters();
    stats->steps = counters.steps;
    stats->realizations = counters.rhs_evaluations;
    stats->contact_events = c.events->contactEvents();
  }
}

}  // namespace lwr
