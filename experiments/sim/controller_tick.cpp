// One tick of the digital controller; its row of the run record is written by
// recordTick (experiments/sim/recorder.h).
#include <cmath>

#include "experiments/sim/recorder.h"
#include "experiments/sim/run_failure.h"
#include "experiments/sim/run_context.h"
#include "model/all_terms.h"
#include "model/joint_friction.h"

namespace lwr {
namespace {

constexpr double kRunawaySpeed_rad_per_s = 100.0;  // far above any LWR joint (max 3.6 rad/s)

// What the dynamic thresholds follow (strategies/collision_monitor.h): the
// measured q̇, the torque commanded over the previous tick, and the joint
// acceleration the controller's model predicts for it at this tick's state
// (M⁻¹ from the task's factorisation of this tick, no second one).
ThresholdInputs thresholdInputs(const Data& terms, const CartesianInverseDynamics& task, const Vec7& qd,
                                const Vec7& tau_prev) {
  ThresholdInputs in;
  in.qd = qd;
  in.tau_model = tau_prev;
  in.qdd_ref = task.massFactor().solve(tau_prev - terms.Cqd - terms.g);
  return in;
}

// The world pose of every link's body frame (its DH frame) in the plant, as
// position and unit quaternion w, x, y, z with w >= 0 (q and -q are the same
// rotation; one sign makes the recorded rows unique). Needs Position stage.
LinkPose plantLinkPoses(const SimbodyPlant& plant, const SimTK::State& s) {
  LinkPose out;
  for (int k = 0; k < kNumJoints; ++k) {
    const SimTK::Transform& X = plant.link(k).getBodyTransform(s);
    SimTK::Vec4 quat = X.R().convertRotationToQuaternion().asVec4();
    if (quat[0] < 0) quat = -quat;
    Vec7& row = out[static_cast<std::size_t>(k)];
    for (int i = 0; i < 3; ++i) row[i] = X.p()[i];
    for (int i = 0; i < 4; ++i) row[3 + i] = quat[i];
  }
  return out;
}

}  // namespace

SimTK::State initialState(RunContext& c) {
  SimTK::State s = c.plant.initialize();
  c.plant.setJointState(s, c.sc.trajectory.q_initial, Vec7::Zero());
  if (c.contact) c.contact->setInitialState(s);  // the body regions' point masses
  c.plant.system().realize(s, SimTK::Stage::Position);
  return s;
}

void controllerTick(RunContext& c, SimTK::State& s) {
  const double dt = c.sc.controlPeriod();
  const long k = std::lround(s.getTime() / dt);
  if (k <= c.last_tick) return;  // a tick already taken (t = 0 is taken by hand)
  c.last_tick = k;
  c.plant.system().realize(s, SimTK::Stage::Velocity);
  const Vec7 q_true = c.plant.jointQ(s), qd_true = c.plant.jointU(s);
  if (!q_true.allFinite() || !qd_true.allFinite()) {
    c.failure = nonFiniteReason(s.getTime(), q_true, qd_true, c.out);
    return;
  }
  if (qd_true.cwiseAbs().maxCoeff() > kRunawaySpeed_rad_per_s) {
    const ContactSnapshot snap = c.contact ? c.contact->evaluate(s) : ContactSnapshot{};
    c.failure = runawayReason(s.getTime(), qd_true, kRunawaySpeed_rad_per_s, c.contact ? &snap : nullptr);
    return;
  }
  const double t = k * dt;
  const CartesianReference ref = c.trajectory.at(t);
  Controller& ctl = c.controller;
  // The controller sees only what its sensors measure.
  Vec7 q = q_true, qd = qd_true;
  if (!ctl.ideal_sensors) ctl.sensors.measure(q_true, qd_true, q, qd);
  computeAllTerms(ctl.model, ctl.terms, q, qd);  // one pass for observer, task and strategy
  ctl.task.updateTask(ctl.terms, qd,
                      {ref.p_m, ref.pd_m_per_s, ref.pdd_m_per_s2, ref.phi_rad, ref.phid_rad_per_s, ref.phidd_rad_per_s2});
  // The observer sees the torque applied over the previous tick (saturated, held), eq. (7).
  const Vec7 f = isZeroFriction(ctl.friction_model) ? Vec7::Zero() : frictionTorque(ctl.friction_model, qd);
  const Vec7 tau_seen = ctl.ideal_sensors ? ctl.tau_applied_prev : ctl.sensors.measuredTorque(ctl.tau_applied_prev);
  const Vec7 r = ctl.observer.update(ctl.terms.M, ctl.terms.CTqd, ctl.terms.g, qd, tau_seen, f);
  if (ctl.monitor.dynamic())
    ctl.monitor.update(t, r, thresholdInputs(ctl.terms, ctl.task, qd, ctl.tau_applied_prev));
  else
    ctl.monitor.update(t, r);
  // Read by `retract` and, with strategy.react_to accidental, by every
  // strategy's detection (docs/pipeline.md); otherwise observation only.
  const PipelineEstimate& estimate = ctl.pipeline.update(ctl.model, ctl.terms, r, ctl.monitor);
  const bool suppressed = ctl.react_accidental_only && estimate.contact_class != ContactClass::Accidental;
  const ControlInput in{t, q, qd, r, ctl.monitor, ctl.terms, &estimate, suppressed};
  const Vec7 tau_cmd = ctl.strategy->torque(in);
  const Vec7 tau = c.sc.control.saturation ? Vec7(tau_cmd.cwiseMax(-c.tau_max).cwiseMin(c.tau_max)) : tau_cmd;
  ctl.tau_applied_prev = tau;

  ContactSnapshot snap;
  Vec7 tau_ext = Vec7::Zero();
  if (c.contact) {
    snap = c.contact->evaluate(s);
    tau_ext = c.contact->jointTorques(s, snap);
  }
  const Vec7 tau_stop = c.stops ? c.stops->torque(q_true, qd_true) : Vec7::Zero();
  const LinkPose link_pose = plantLinkPoses(c.plant, s);
  c.plant.setJointTorques(s, tau);  // after reading the state: invalidates Dynamics only

  recordTick({t, q_true, qd_true, q, qd, !ctl.ideal_sensors, tau, tau_cmd, tau_ext, tau_stop, r, ctl.monitor, ctl.task,
              snap, ctl.strategy->mode(in), link_pose, estimate},
             c.out);
}

}  // namespace lwr
