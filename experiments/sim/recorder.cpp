#include "experiments/sim/recorder.h"

#include <string>

#include "contact/contact_snapshot.h"
#include "strategies/cartesian_controller.h"
#include "strategies/collision_monitor.h"
#include "strategies/collision_pipeline.h"

namespace lwr {
namespace {

// The one place that computes each recorded value (field list:
// analysis/run_record.h).
RecordRow makeRow(const TickSample& s) {
  RecordRow row;
  row.t = s.t_s;
  row.q = s.q_true;
  row.qd = s.qd_true;
  row.q_meas = s.q;
  row.qd_meas = s.qd;
  row.tau = s.tau;
  row.tau_cmd = s.tau_cmd;
  row.tau_ext = s.tau_ext;
  row.tau_stop = s.tau_stop;
  row.r = s.r;
  row.CD = s.monitor.CD();
  row.r_CD = s.monitor.rCD();
  row.r_low = s.monitor.thresholds();
  row.x = s.task.x();
  row.x_d = s.task.xDesired();
  row.e_pos = s.task.error().head<3>();
  row.e_ori = s.task.error().tail<3>();
  for (int j = 0; j < kNumJoints; ++j) {
    const LinkContact& lc = s.contact.links[static_cast<std::size_t>(j)];
    row.contact_force[static_cast<std::size_t>(j)] = lc.force_N;
    row.contact_point[static_cast<std::size_t>(j)] = lc.point_m;
    row.penetration[j] = lc.penetration_m;
    row.penetration_rate[j] = lc.penetration_rate_m_per_s;
    row.contact_point_speed[j] = lc.active ? lc.point_velocity_m_per_s.norm() : 0.0;
  }
  row.contact_force_total = s.contact.total_force_N;
  row.contact_link = s.contact.strongest_link + 1;
  for (std::size_t i = 0; i < kMaxObstacles; ++i) {
    const ObstacleRecord& o = s.contact.obstacles[i];
    row.obstacle_position[i] = o.position_m;
    row.obstacle_force[i] = o.force_N;
    row.obstacle_point[i] = o.point_m;
    row.obstacle_link[i] = o.strongest_link + 1;
  }
  row.mode = static_cast<int>(s.mode);
  row.link_pose = s.link_pose;
  row.isolated_link = s.estimate.link;
  row.force_estimate = s.estimate.force_N;
  row.contact_point_estimate = s.estimate.point_m;
  row.contact_class = static_cast<int>(s.estimate.contact_class);
  return row;
}

}  // namespace

RunEvent modeEvent(const ModeChange& change) {
  return {change.t_s, std::string("mode_") + modeName(change.mode), change.joint, change.value};
}

void recordTick(const TickSample& sample, RunResult& out) {
  if (const auto& change = sample.monitor.lastChange()) out.events.push_back(modeEvent(*change));
  const RecordRow row = makeRow(sample);
  forEachRecordField(
      [&](const RecordField& field, auto& series, const auto& value) {
        if (field.presence == Presence::Always || sample.measured) series.push_back(value);
      },
      out, row);
}

}  // namespace lwr
