// The plant integrated by a Simbody integrator: the controller as a periodic
// event handler at control.rate, the plant's event witnesses (contact gaps,
// stop margins: experiments/sim/plant_events.h) as triggered event handlers
// located to integrator.event_localization.
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "experiments/sim/integrator_choice.h"
#include "experiments/sim/plant_events.h"
#include "experiments/sim/run_context.h"
#include "experiments/sim/run_failure.h"

namespace lwr {
namespace {

class ControllerHandler : public SimTK::PeriodicEventHandler {
 public:
  explicit ControllerHandler(RunContext& c) : PeriodicEventHandler(c.sc.controlPeriod()), c_(c) {}
  void handleEvent(SimTK::State& s, SimTK::Real, bool& terminate) const override {
    controllerTick(c_, s);
    if (!c_.failure.empty()) terminate = true;
  }

 private:
  RunContext& c_;
};

// One witness of the plant's events (experiments/sim/plant_events.h): a
// link's contact gap or a joint's stop margin. The handler only records (it
// changes nothing in the State), so the integrator is not restarted.
class WitnessHandler : public SimTK::TriggeredEventHandler {
 public:
  WitnessHandler(PlantEvents& events, int witness, double window_fraction)
      : TriggeredEventHandler(SimTK::Stage::Position), events_(events), witness_(witness) {
    getTriggerInfo().setTriggerOnRisingSignTransition(true);
    getTriggerInfo().setTriggerOnFallingSignTransition(true);
    getTriggerInfo().setRequiredLocalizationTimeWindow(window_fraction);
  }
  SimTK::Real getValue(const SimTK::State& s) const override { return events_.witness(s, witness_, false); }
  // The witness is ~0 here; its sign is not reliable, the toggle inside PlantEvents is.
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override { events_.crossed(s, witness_); }

 private:
  PlantEvents& events_;
  int witness_;
};

std::unique_ptr<SimTK::Integrator> makeIntegrator(const Scenario& sc, const SimTK::MultibodySystem& system) {
  const IntegratorConfig& ic = sc.integrator;
  std::unique_ptr<SimTK::Integrator> integ;
  if (ic.kind == "rk-merson") {
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  } else if (ic.kind == "rk3") {
    integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
  } else if (ic.kind == "verlet") {
    integ = std::make_unique<SimTK::VerletIntegrator>(system);
  } else if (ic.kind == "cpodes") {
    integ = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  } else {
    throw std::invalid_argument("integrator: unknown method '" + ic.kind +
                                "'; allowed: rk-merson, rk3, verlet, cpodes");
  }
  integ->setAccuracy(ic.accuracy);
  // Events are seen as sign changes between steps, so the step is bounded
  // by the control period (or less).
  integ->setMaximumStepSize(maxStep(ic, sc.controlPeriod()));
  return integ;
}

// One handler per witness; adding handlers changes the topology, so the
// state is rebuilt (at rest at q_initial, as before).
SimTK::State addWitnessHandlers(RunContext& c, double window_fraction) {
  SimTK::MultibodySystem& system = c.plant.system();
  for (int i = 0; i < c.events->numWitnesses(); ++i)
    system.addEventHandler(new WitnessHandler(*c.events, i, window_fraction));
  SimTK::State s = system.realizeTopology();
  c.plant.setJointState(s, c.sc.trajectory.q_initial, Vec7::Zero());
  if (c.contact) c.contact->setInitialState(s);  // as initialState() does
  system.realize(s, SimTK::Stage::Position);
  return s;
}

}  // namespace

void integrateWithSimbody(RunContext& c, SimulationStats* stats) {
  const Scenario& sc = c.sc;
  SimTK::MultibodySystem& system = c.plant.system();
  system.addEventHandler(new ControllerHandler(c));
  // Localisation window = accuracy × time scale × fraction.
  const double window_fraction =
      std::min(1.0, sc.integrator.event_localization / (sc.integrator.accuracy * system.getDefaultTimeScale()));
  SimTK::State s = initialState(c);
  if (c.events->numWitnesses() > 0) s = addWitnessHandlers(c, window_fraction);
  c.events->start(s);
  controllerTick(c, s);  // tick 0

  std::unique_ptr<SimTK::Integrator> integ = makeIntegrator(sc, system);
  // Return after every accepted step (and event), for PlantEvents::sample;
  // the steps themselves are the same.
  integ->setReturnEveryInternalStep(true);
  SimTK::TimeStepper ts(system, *integ);
  ts.setReportAllSignificantStates(true);
  const double t_end = sc.totalDuration() + 0.5 * sc.controlPeriod();
  const double t_last_row = static_cast<double>(std::lround(sc.totalDuration() / sc.controlPeriod())) * sc.controlPeriod();
  // The step budget of one control period (integrator.max_steps_per_tick):
  // steps are counted from the last tick, so the run ends in bounded work.
  const long budget = sc.integrator.max_steps_per_tick;
  long tick_seen = c.last_tick, steps_at_tick = 0;
  try {
    ts.initialize(s);
    while (!integ->isSimulationOver() && ts.getState().getTime() < t_end) {
      ts.stepTo(t_end);
      if (c.last_tick != tick_seen) {
        tick_seen = c.last_tick;
        steps_at_tick = integ->getNumStepsTaken();
      } else if (integ->getNumStepsTaken() - steps_at_tick > budget) {
        c.failure = "integrator: " + stepBudgetReason(budget, static_cast<double>(tick_seen) * sc.controlPeriod(),
                                                      ts.getState().getTime());
        break;
      }
      // The half period after the last tick only lets that tick fire: no row records it.
      if (ts.getState().getTime() <= t_last_row)
        c.events->sample(ts.getState());
    }
  } catch (const std::exception& e) {
    c.failure = std::string("integrator: ") + e.what();
  }
  if (c.failure.empty() && integ->isSimulationOver() &&
      integ->getTerminationReason() == SimTK::Integrator::AnUnrecoverableErrorOccurred)
    c.failure = "integrator: unrecoverable error";
  c.events->finish(static_cast<double>(c.last_tick) * sc.controlPeriod());
  if (stats) {
    stats->steps = integ->getNumStepsTaken();
    stats->realizations = integ->getNumRealizations();
    stats->contact_events = c.events->contactEvents();
  }
}

}  // namespace lwr
