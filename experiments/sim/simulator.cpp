#include "experiments/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "contact/obstacle_contact.h"
#include "experiments/sim/cvode_solver.h"
#include "experiments/sim/recorder.h"
#include "experiments/sim/sensors.h"
#include "experiments/sim/trajectory.h"
#include "model/kinematics.h"
#include "model/simbody_plant.h"
#include "model/all_terms.h"
#include "model/joint_friction.h"
#include "strategies/cartesian_controller.h"
#include "strategies/collision_monitor.h"
#include "strategies/momentum_observer.h"
#include "strategies/strategy.h"

namespace lwr {
namespace {

constexpr double kRunawaySpeed_rad_per_s = 100.0;  // far above any LWR joint (max 3.6 rad/s)

// Unmodelled constant external forces from a start time on (observer
// studies): a joint torque, and a world-frame force at a point of one link.
class Disturbance : public BodyForceSource {
 public:
  Disturbance(const SimbodyPlant& plant, const Scenario& sc) : plant_(plant), sc_(sc) {}
  void addBodyForces(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& F) const override {
    if (s.getTime() < sc_.disturbance_start_s || sc_.disturbance_link == 0) return;
    const Vec3& p = sc_.disturbance_point_m;
    const Vec3& f = sc_.disturbance_force_N;
    plant_.link(sc_.disturbance_link - 1)
        .applyForceToBodyPoint(s, SimTK::Vec3(p.x(), p.y(), p.z()), SimTK::Vec3(f.x(), f.y(), f.z()), F);
  }
  void addMobilityForces(const SimTK::State& s, SimTK::Vector& f) const override {
    if (s.getTime() < sc_.disturbance_start_s) return;
    for (int k = 0; k < kNumJoints; ++k) f[plant_.link(k).getFirstUIndex(s)] += sc_.disturbance_torque_Nm[k];
  }
  double potentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const SimbodyPlant& plant_;
  const Scenario& sc_;
};

// Joint friction in the plant: the generalized force −f(q̇).
class PlantFriction : public BodyForceSource {
 public:
  PlantFriction(const SimbodyPlant& plant, const JointFriction& f) : plant_(plant), f_(f) {}
  void addBodyForces(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&) const override {}
  void addMobilityForces(const SimTK::State& s, SimTK::Vector& out) const override {
    const Vec7 f = f_.torque(plant_.jointU(s));
    for (int k = 0; k < kNumJoints; ++k) out[plant_.link(k).getFirstUIndex(s)] -= f[k];
  }
  double potentialEnergy(const SimTK::State&) const override { return 0.0; }

 private:
  const SimbodyPlant& plant_;
  JointFriction f_;
};

// The controller side of one run: its model, the observer, the monitor and
// the strategy, with its workspace (the controller sees nothing else).
struct Controller {
  const Model& model;
  CartesianInverseDynamics task;
  MomentumObserver observer;
  CollisionMonitor monitor;
  std::unique_ptr<Strategy> strategy;
  Data terms;
  Vec7 tau_applied_prev = Vec7::Zero();
  JointFriction friction_model;  // the observer's f (eq. 7); zero: none
  Sensors sensors;
  bool ideal_sensors;
};

// Everything one run shares between the controller tick and the event handlers.
struct RunContext {
  const Scenario& sc;
  SimbodyPlant& plant;
  const ObstacleContact* contact;
  const LineTrajectory& trajectory;
  Controller& controller;
  Vec7 tau_max;
  RunResult& out;
  long last_tick = -1;
  std::string failure;
};

// The digital controller: samples the true q, q̇ at t_k, computes τ, saturates,
// holds it (DiscreteForces), and records row k.
void controllerTick(RunContext& c, SimTK::State& s) {
  const double dt = c.sc.controlPeriod();
  const long k = std::lround(s.getTime() / dt);
  if (k <= c.last_tick) return;  // a tick already taken (t = 0 is taken by hand)
  c.last_tick = k;
  c.plant.system().realize(s, SimTK::Stage::Velocity);
  const Vec7 q_true = c.plant.jointQ(s), qd_true = c.plant.jointU(s);
  if (!q_true.allFinite() || !qd_true.allFinite()) {
    c.failure = "non-finite joint state at t = " + std::to_string(s.getTime()) + " s";
    return;
  }
  if (qd_true.cwiseAbs().maxCoeff() > kRunawaySpeed_rad_per_s) {
    c.failure = "runaway joint speed at t = " + std::to_string(s.getTime()) + " s";
    return;
  }
  const double t = k * dt;
  const CartesianReference ref = c.trajectory.at(t);
  Controller& ctl = c.controller;
  // The controller sees only what its sensors measure.
  Vec7 q = q_true, qd = qd_true;
  if (!ctl.ideal_sensors) ctl.sensors.measure(q_true, qd_true, q, qd);
  computeAllTerms(ctl.model, ctl.terms, q, qd);  // one pass for observer, task and strategy
  ctl.task.updateTask(ctl.terms, qd, {ref.p_m, ref.pd_m_per_s, ref.pdd_m_per_s2});
  // The observer sees the torque applied over the previous tick (saturated, held), eq. (7).
  const Vec7 f = ctl.friction_model.isZero() ? Vec7::Zero() : ctl.friction_model.torque(qd);
  const Vec7 tau_seen = ctl.ideal_sensors ? ctl.tau_applied_prev : ctl.sensors.measuredTorque(ctl.tau_applied_prev);
  const Vec7 r = ctl.observer.update(ctl.terms.M, ctl.terms.CTqd, ctl.terms.g, qd, tau_seen, f);
  ctl.monitor.update(t, r);
  const ControlInput in{t, q, qd, r, ctl.monitor, ctl.terms};
  const Vec7 tau_cmd = ctl.strategy->torque(in);
  const Vec7 tau = c.sc.saturation ? Vec7(tau_cmd.cwiseMax(-c.tau_max).cwiseMin(c.tau_max)) : tau_cmd;
  ctl.tau_applied_prev = tau;

  ContactSnapshot snap;
  Vec7 tau_ext = Vec7::Zero();
  if (c.contact) {
    snap = c.contact->evaluate(s);
    tau_ext = c.contact->jointTorques(s, snap);
  }
  c.plant.setJointTorques(s, tau);  // after reading the state: invalidates Dynamics only

  recordTick({t, q_true, qd_true, q, qd, !ctl.ideal_sensors, tau, tau_cmd, tau_ext, r, ctl.monitor, ctl.task, snap,
              ctl.strategy->mode(in)},
             c.out);
}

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
  std::unique_ptr<SimTK::Integrator> integ;
  if (sc.integrator == "rk-merson") {
    integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  } else if (sc.integrator == "rk3") {
    integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
  } else if (sc.integrator == "verlet") {
    integ = std::make_unique<SimTK::VerletIntegrator>(system);
  } else if (sc.integrator == "cpodes") {
    integ = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  } else {
    throw std::invalid_argument("integrator: unknown method '" + sc.integrator +
                                "'; allowed: rk-merson, rk3, verlet, cpodes");
  }
  integ->setAccuracy(sc.accuracy);
  // Build-notes item 6: events are seen as sign changes between steps, so the
  // step is bounded by the control period (or less).
  integ->setMaximumStepSize(sc.max_step_s > 0.0 ? std::min(sc.max_step_s, sc.controlPeriod()) : sc.controlPeriod());
  return integ;
}

// The plant integrated by SUNDIALS CVODE instead of a Simbody integrator:
// y = (q, q̇) of the joints, y' from Simbody's realize(Acceleration) (the
// implicit-armature plant, so q̈ = (M + B)⁻¹(τ + τ_K − Cq̇ − g − f) with every
// term from Simbody), contact onset and loss as root functions (the links'
// signed gaps), and a re-initialisation at every controller tick, where the
// held torque jumps. The ticks themselves run controllerTick() as the
// periodic handler does on the Simbody path, so the record is the same.
void integrateWithCvode(RunContext& c, SimTK::State& s, long& contact_events, SimulationStats* stats) {
  const SimTK::MultibodySystem& sys = c.plant.system();
  const int nq = s.getNQ(), nu = s.getNU();
  if (s.getNY() != nq + nu || nq != kNumJoints)
    throw std::logic_error("cvode: the plant's state is not (q, u) of the 7 joints (rotor bodies?)");
  const int n = nq + nu;
  const int num_roots = c.contact ? kNumJoints : 0;
  std::string callback_error;

  auto load = [&](double t, const double* y) {
    s.setTime(t);
    SimTK::Vector& q = s.updQ();
    for (int i = 0; i < nq; ++i) q[i] = y[i];
    SimTK::Vector& u = s.updU();
    for (int i = 0; i < nu; ++i) u[i] = y[nq + i];
  };
  auto rhs = [&](double t, const double* y, double* ydot) -> int {
    try {
      load(t, y);
      sys.realize(s, SimTK::Stage::Acceleration);
    } catch (const std::exception& e) {
      callback_error = e.what();
      return -1;
    }
    const SimTK::Vector& qdot = s.getQDot();
    const SimTK::Vector& udot = s.getUDot();
    for (int i = 0; i < nq; ++i) ydot[i] = qdot[i];
    for (int i = 0; i < nu; ++i) ydot[nq + i] = udot[i];
    return 0;
  };
  // Root j is link j's gap while the link is free (onset where it reaches
  // 0), and the gap minus kLossHysteresis_m while it touches (loss once it
  // has reopened by 1 nm, a few ns after the zero crossing). Each root
  // toggles the link and restarts CVODE, so every root function starts a
  // distance from zero: a stiff contact that chatters within roundoff of
  // gap = 0 cannot stop CVODE ("root found at and very near t") or be found
  // twice.
  constexpr double kLossHysteresis_m = 1e-9;
  std::vector<bool> touching(static_cast<std::size_t>(num_roots));
  if (c.contact) {
    sys.realize(s, SimTK::Stage::Position);
    for (int j = 0; j < num_roots; ++j) touching[j] = c.contact->gap(s, j) < 0.0;
  }
  auto roots = [&](double t, const double* y, double* g) -> int {
    try {
      load(t, y);
      sys.realize(s, SimTK::Stage::Position);
      for (int j = 0; j < num_roots; ++j) g[j] = c.contact->gap(s, j) - (touching[j] ? kLossHysteresis_m : 0.0);
    } catch (const std::exception& e) {
      callback_error = e.what();
      return -1;
    }
    return 0;
  };

  const Scenario& sc = c.sc;
  const double dt = sc.controlPeriod();
  CvodeOptions options;
  options.method = parseCvodeMethod(sc.integrator);
  options.rel_tol = sc.accuracy;
  options.abs_tol = sc.abs_tolerance > 0.0 ? sc.abs_tolerance : sc.accuracy;
  options.max_step = sc.max_step_s > 0.0 ? std::min(sc.max_step_s, dt) : dt;
  CvodeSolver solver(n, num_roots, options, rhs, roots);

  std::vector<double> y(static_cast<std::size_t>(n));
  const long last_tick = std::lround(sc.duration() / dt);
  try {
    for (long k = c.last_tick; k < last_tick && c.failure.empty(); ++k) {
      for (int i = 0; i < nq; ++i) y[i] = s.getQ()[i];
      for (int i = 0; i < nu; ++i) y[nq + i] = s.getU()[i];
      const double t1 = static_cast<double>(k + 1) * dt;
      // The held torque jumped at t_k: restart at order 1. Half the step CVODE
      // would have tried next is a good first step for it (measured on the
      // scene: 10-40 % fewer right-hand sides than CVODE's own estimate).
      solver.reinitialize(static_cast<double>(k) * dt, y.data(), k > 0 ? std::min(dt, 0.5 * solver.nextStep()) : 0.0);
      for (;;) {
        const CvodeSolver::Result r = solver.advance(t1, y.data());
        if (!r.root) break;
        solver.invalidateJacobian();  // the contact stiffness entered or left the Jacobian
        for (int j = 0; j < num_roots; ++j) {
          if (r.roots_found[j] == 0) continue;
          touching[j] = !touching[j];
          c.out.events.push_back({r.t, touching[j] ? "contact_onset" : "contact_loss", j + 1, 0.0});
          ++contact_events;
        }
        // The root functions changed with the toggle, and the force law has
        // a kink here: restart at the root.
        solver.reinitialize(r.t, y.data());
      }
      load(t1, y.data());
      controllerTick(c, s);
    }
  } catch (const std::exception& e) {
    c.failure = std::string("integrator: ") + e.what() + (callback_error.empty() ? "" : " (" + callback_error + ")");
  }
  if (stats) {
    const CvodeCounters counters = solver.counters();
    stats->steps = counters.steps;
    stats->realizations = counters.rhs_evaluations;
    stats->contact_events = contact_events;
  }
}

}  // namespace

LwrParameters scaledParameters(const LwrParameters& params, const Scenario& scenario) {
  LwrParameters p = params;
  p.rotor_inertia_kg_m2 *= scenario.rotor_inertia_scale;
  return p;
}

RunResult simulateRun(const Scenario& sc, const LwrParameters& plant_params, const LwrParameters& controller_params,
                      SimulationStats* stats) {
  RunResult out;
  out.name = sc.name;
  const LwrParameters pp = scaledParameters(plant_params, sc);
  const LwrParameters cp = scaledParameters(controller_params, sc);

  SimbodyPlant plant(pp, sc.rotor_model == "constrained" ? RotorModel::ConstrainedBodies : RotorModel::ImplicitArmature);
  std::unique_ptr<ObstacleContact> contact;
  if (sc.obstacle_enabled) {
    const SphereObstacle sphere{sc.obstacle_center_m, sc.obstacle_radius_m, sc.obstacle_stiffness_N_per_mn,
                                sc.obstacle_exponent, sc.obstacle_damping_s_per_m};
    contact = std::make_unique<ObstacleContact>(plant, pp, sphere);
    plant.addBodyForceSource(contact.get());
  }
  const JointFriction friction{sc.friction_viscous_Nms_per_rad, sc.friction_coulomb_Nm, sc.friction_smoothing_rad_per_s};
  std::unique_ptr<PlantFriction> plant_friction;
  if (!friction.isZero()) {
    plant_friction = std::make_unique<PlantFriction>(plant, friction);
    plant.addBodyForceSource(plant_friction.get());
  }
  std::unique_ptr<Disturbance> disturbance;
  if (!sc.disturbance_torque_Nm.isZero() || (sc.disturbance_link != 0 && !sc.disturbance_force_N.isZero())) {
    disturbance = std::make_unique<Disturbance>(plant, sc);
    plant.addBodyForceSource(disturbance.get());
  }

  // The reference starts at the flange pose of the initial configuration
  // (controller's model) and keeps its orientation R_0.
  const Model cmodel = buildModel(cp);
  Data d;
  forwardKinematics(cmodel, d, sc.q_initial_rad);
  const Pose start = flangePose(cmodel, d);
  const LineTrajectory trajectory(start.p + sc.start_offset_m, sc.line_direction, makeProfile(sc), sc.rest_before_s);
  StrategyGains gains;
  gains.K_V0 = sc.K_V0_Nms_per_rad;
  gains.K_R0 = sc.K_R0;
  gains.K_R = sc.K_R;
  gains.K_V = sc.K_V_Nms_per_rad;
  gains.K_V_reflex = sc.K_V_reflex_Nms_per_rad;
  gains.projector = parseNullProjector(sc.null_projector);
  gains.excitation_amplitude_Nm = sc.excitation_amplitude_Nm;
  gains.excitation_frequency_Hz = sc.excitation_frequency_Hz;
  SensorOptions sensor_options;
  sensor_options.encoder_bits = sc.sensors_encoder_bits;
  sensor_options.velocity_filter_Hz = sc.sensors_velocity_filter_Hz;
  sensor_options.q_noise_rad = sc.sensors_q_noise_rad;
  sensor_options.tau_noise_Nm = sc.sensors_tau_noise_Nm;
  sensor_options.seed = static_cast<std::uint64_t>(sc.sensors_seed);
  MonitorThresholds thresholds{sc.detectionThresholds(), sc.r_relax_Nm, sc.r_abort_Nm, sc.relax_hysteresis_Nm};
  Controller controller{cmodel,
                        CartesianInverseDynamics(cmodel, start.R, sc.Kp_per_s2, sc.Kd_per_s),
                        MomentumObserver(sc.K_I_per_s, sc.controlPeriod(), parseObserverQuadrature(sc.observer_quadrature),
                                         parseObserverFilter(sc.observer_filter)),
                        CollisionMonitor(thresholds),
                        nullptr,
                        Data(),
                        Vec7::Zero(),
                        JointFriction{sc.observer_friction_scale * friction.viscous_Nms_per_rad,
                                      sc.observer_friction_scale * friction.coulomb_Nm,
                                      friction.smoothing_rad_per_s},
                        Sensors(sensor_options, sc.controlPeriod()),
                        sensor_options.ideal()};
  controller.strategy = makeStrategy(sc.strategy, controller.task, gains);

  RunContext ctx{sc, plant, contact.get(), trajectory, controller, pp.tau_max_Nm, out, -1, ""};
  const bool cvode = isCvodeIntegrator(sc.integrator);  // drives the ticks and roots itself
  if (!cvode) plant.system().addEventHandler(new ControllerHandler(ctx));
  long contact_events = 0;
  // Localisation window = accuracy × time scale × fraction (build-notes item 6).
  const double window_fraction =
      std::min(1.0, sc.event_localization_s / (sc.accuracy * plant.system().getDefaultTimeScale()));

  SimTK::State s = plant.initialize();
  plant.setJointState(s, sc.q_initial_rad, Vec7::Zero());
  plant.system().realize(s, SimTK::Stage::Position);
  if (contact && !cvode) {
    for (int k = 0; k < kNumJoints; ++k)
      plant.system().addEventHandler(
          new ContactHandler(*contact, k, out.events, contact_events, contact->gap(s, k) < 0.0, window_fraction));
    // Adding handlers changes the topology: realize it again and restore the state.
    SimTK::State s2 = plant.system().realizeTopology();
    plant.setJointState(s2, sc.q_initial_rad, Vec7::Zero());
    s = s2;
  }
  controllerTick(ctx, s);  // tick 0
  if (cvode) {
    integrateWithCvode(ctx, s, contact_events, stats);
    if (!ctx.failure.empty()) out.status = RunStatus::failure(ctx.failure);
    return out;
  }

  std::unique_ptr<SimTK::Integrator> integ = makeIntegrator(sc, plant.system());
  SimTK::TimeStepper ts(plant.system(), *integ);
  ts.setReportAllSignificantStates(false);
  try {
    ts.initialize(s);
    ts.stepTo(sc.duration() + 0.5 * sc.controlPeriod());
  } catch (const std::exception& e) {
    ctx.failure = std::string("integrator: ") + e.what();
  }
  if (ctx.failure.empty() && integ->isSimulationOver() &&
      integ->getTerminationReason() == SimTK::Integrator::AnUnrecoverableErrorOccurred)
    ctx.failure = "integrator: unrecoverable error";
  if (!ctx.failure.empty()) out.status = RunStatus::failure(ctx.failure);
  if (stats) {
    stats->steps = integ->getNumStepsTaken();
    stats->realizations = integ->getNumRealizations();
    stats->contact_events = contact_events;
  }
  return out;
}

}  // namespace lwr
