// The plant integrated by a Simbody integrator: the controller as a periodic
// event handler at control.rate, contact onset and loss of each link as a
// triggered event handler located to integrator.event_localization.
#include <algorithm>
#include <memory>
#include <stdexcept>

#include "experiments/sim/integrator_choice.h"
#include "experiments/sim/run_context.h"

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

// Contact onset/loss of one link: the witness is its capsule's signed gap. The
// handler only records (it changes nothing in the State), so the integrator
// is not restarted.
class ContactHandler : public SimTK::TriggeredEventHandler {
 public:
  ContactHandler(const ObstacleContact& contact, int link, std::vector<RunEvent>& log, long& count, bool touching,
                 double window_fraction)
      : TriggeredEventHandler(SimTK::Stage::Position),
        contact_(contact),
        link_(link),
        log_(log),
        count_(count),
        touching_(touching) {
    getTriggerInfo().setTriggerOnRisingSignTransition(true);
    getTriggerInfo().setTriggerOnFallingSignTransition(true);
    getTriggerInfo().setRequiredLocalizationTimeWindow(window_fraction);
  }
  SimTK::Real getValue(const SimTK::State& s) const override { return contact_.gap(s, link_); }
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    touching_ = !touching_;  // the witness is ~0 here; its sign is not reliable, the toggle is
    log_.push_back({s.getTime(), touching_ ? "contact_onset" : "contact_loss", link_ + 1, 0.0});
    ++count_;
  }

 private:
  const ObstacleContact& contact_;
  int link_;
  std::vector<RunEvent>& log_;
  long& count_;
  mutable bool touching_;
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

// One contact handler per link; adding handlers changes the topology, so the
// state is rebuilt (at rest at q_initial, as before).
SimTK::State addContactHandlers(RunContext& c, const SimTK::State& s0, long& contact_events, double window_fraction) {
  SimTK::MultibodySystem& system = c.plant.system();
  for (int k = 0; k < kNumJoints; ++k)
    system.addEventHandler(
        new ContactHandler(*c.contact, k, c.out.events, contact_events, c.contact->gap(s0, k) < 0.0, window_fraction));
  SimTK::State s = system.realizeTopology();
  c.plant.setJointState(s, c.sc.trajectory.q_initial, Vec7::Zero());
  return s;
}

}  // namespace

void integrateWithSimbody(RunContext& c, SimulationStats* stats) {
  const Scenario& sc = c.sc;
  SimTK::MultibodySystem& system = c.plant.system();
  system.addEventHandler(new ControllerHandler(c));
  long contact_events = 0;
  // Localisation window = accuracy × time scale × fraction.
  const double window_fraction =
      std::min(1.0, sc.integrator.event_localization / (sc.integrator.accuracy * system.getDefaultTimeScale()));
  SimTK::State s = initialState(c);
  if (c.contact) s = addContactHandlers(c, s, contact_events, window_fraction);
  controllerTick(c, s);  // tick 0

  std::unique_ptr<SimTK::Integrator> integ = makeIntegrator(sc, system);
  SimTK::TimeStepper ts(system, *integ);
  ts.setReportAllSignificantStates(false);
  try {
    ts.initialize(s);
    ts.stepTo(sc.totalDuration() + 0.5 * sc.controlPeriod());
  } catch (const std::exception& e) {
    c.failure = std::string("integrator: ") + e.what();
  }
  if (c.failure.empty() && integ->isSimulationOver() &&
      integ->getTerminationReason() == SimTK::Integrator::AnUnrecoverableErrorOccurred)
    c.failure = "integrator: unrecoverable error";
  if (stats) {
    stats->steps = integ->getNumStepsTaken();
    stats->realizations = integ->getNumRealizations();
    stats->contact_events = contact_events;
  }
}

}  // namespace lwr
