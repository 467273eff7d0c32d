// One tick of the digital controller and its row of the run record.
#include <cmath>

#include "experiments/sim/run_context.h"
#include "model/all_terms.h"
#include "model/joint_friction.h"

namespace lwr {
namespace {

constexpr double kRunawaySpeed_rad_per_s = 100.0;  // far above any LWR joint (max 3.6 rad/s)

// Row k of the run record (analysis/run_result.h): the true state, what the
// controller measured and computed, and the contact's ground truth.
void recordTick(RunContext& c, const Controller& ctl, double t, const Vec7& q_true, const Vec7& qd_true, const Vec7& q,
                const Vec7& qd, const Vec7& tau, const Vec7& tau_cmd, const Vec7& tau_ext, const Vec7& r,
                const ContactSnapshot& snap, const ControlInput& in) {
  RunResult& o = c.out;
  o.t.push_back(t);
  o.q.push_back(q_true);
  o.qd.push_back(qd_true);
  if (!ctl.ideal_sensors) {
    o.q_meas.push_back(q);
    o.qd_meas.push_back(qd);
  }
  o.tau.push_back(tau);
  o.tau_cmd.push_back(tau_cmd);
  o.tau_ext.push_back(tau_ext);
  o.r.push_back(r);
  o.CD.push_back(ctl.monitor.CD());
  o.r_CD.push_back(ctl.monitor.rCD());
  o.x.push_back(ctl.task.x());
  o.x_d.push_back(ctl.task.xDesired());
  o.e_pos.push_back(ctl.task.error().head<3>());
  o.e_ori.push_back(ctl.task.error().tail<3>());
  std::array<Vec3, kNumJoints> force{}, point{};
  Vec7 pen = Vec7::Zero(), pen_rate = Vec7::Zero(), speed = Vec7::Zero();
  for (int j = 0; j < kNumJoints; ++j) {
    const LinkContact& lc = snap.links[j];
    force[j] = lc.force_N;
    point[j] = lc.point_m;
    pen[j] = lc.penetration_m;
    pen_rate[j] = lc.penetration_rate_m_per_s;
    speed[j] = lc.active ? lc.point_velocity_m_per_s.norm() : 0.0;
  }
  o.contact_force.push_back(force);
  o.contact_point.push_back(point);
  o.penetration.push_back(pen);
  o.penetration_rate.push_back(pen_rate);
  o.contact_point_speed.push_back(speed);
  o.contact_force_total.push_back(snap.total_force_N);
  o.contact_link.push_back(snap.strongest_link + 1);
  o.mode.push_back(static_cast<int>(ctl.strategy->mode(in)));
}

}  // namespace

SimTK::State initialState(RunContext& c) {
  SimTK::State s = c.plant.initialize();
  c.plant.setJointState(s, c.sc.trajectory.q_initial, Vec7::Zero());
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
  const Vec7 f = isZeroFriction(ctl.friction_model) ? Vec7::Zero() : frictionTorque(ctl.friction_model, qd);
  const Vec7 tau_seen = ctl.ideal_sensors ? ctl.tau_applied_prev : ctl.sensors.measuredTorque(ctl.tau_applied_prev);
  const Vec7 r = ctl.observer.update(ctl.terms.M, ctl.terms.CTqd, ctl.terms.g, qd, tau_seen, f);
  ctl.monitor.update(t, r, &c.out.events);
  const ControlInput in{t, q, qd, r, ctl.monitor, ctl.terms};
  const Vec7 tau_cmd = ctl.strategy->torque(in);
  const Vec7 tau = c.sc.control.saturation ? Vec7(tau_cmd.cwiseMax(-c.tau_max).cwiseMin(c.tau_max)) : tau_cmd;
  ctl.tau_applied_prev = tau;

  ContactSnapshot snap;
  Vec7 tau_ext = Vec7::Zero();
  if (c.contact) {
    snap = c.contact->evaluate(s);
    tau_ext = c.contact->jointTorques(s, snap);
  }
  c.plant.setJointTorques(s, tau);  // after reading the state: invalidates Dynamics only

  recordTick(c, ctl, t, q_true, qd_true, q, qd, tau, tau_cmd, tau_ext, r, snap, in);
}

}  // namespace lwr
