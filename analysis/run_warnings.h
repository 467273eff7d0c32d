#pragma once
// The warnings of one run that its record shows (docs/design.md sec. 12):
// what no real arm could do, or what the scenario did not ask for, in a run
// that otherwise ends `ok`. Pure, like the metrics: no Simbody, no HDF5; the
// limits come in through WarningContext. One warning is one line of text
// (no newline inside), naming the joint or link (1..7), the size and when.
//
//  position   a joint beyond its position limit on some tick (ratio
//             |q − mid| / half-range > 1), or any `stop_onset` event (an end
//             stop reached, possibly between two ticks); the worst joint with
//             its ratio, q, limits and time, the others listed.
//  speed      |q̇_j| / q̇_max,j > 1 on some tick: the worst joint, ratio, time.
//  saturation more than checks.saturation_ticks ticks with some
//             |τ_cmd,j| > τ_max,j (the metric saturated_ticks): the joints and
//             the first such tick.
//  task       task_completed = 0 in a run that ended ok although the scenario
//             asked for no abandonment of the task (abort_requested false):
//             the final position and orientation errors.
//  contact    a contact_onset/contact_loss pair of one link with no controller
//             tick in [onset, loss]: the rows, and so the metrics read from
//             them, never saw it; the link, how long, when.
// Every comparison is strict: a ratio of exactly 1, exactly
// checks.saturation_ticks saturated ticks, a tick exactly at an onset or a
// loss give no warning.
#include <string>
#include <vector>

#include "analysis/checks_config.h"
#include "analysis/metrics.h"
#include "analysis/run_result.h"

namespace lwr {

// The largest ratio over the ticks and joints, with its joint and tick.
struct JointExtreme {
  double ratio = std::numeric_limits<double>::quiet_NaN();  // NaN: no rows, a limit missing, a NaN state
  int joint = 0;                                            // 1..7; 0 when ratio is NaN
  double t_s = std::numeric_limits<double>::quiet_NaN();    // when
  double value = std::numeric_limits<double>::quiet_NaN();  // q_j (rad) or q̇_j (rad/s) then
  Vec7 per_joint = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());  // each joint's maximum
};

// |q_j − m_j| / h_j with m = (q_min + q_max)/2 and h = (q_max − q_min)/2: 0 in
// the middle of the range and 1 at either limit, whatever the limits' signs
// (the metric max_joint_position_ratio). NaN unless q_min < q_max, finite.
double jointPositionRatio(double q, double q_min, double q_max);
JointExtreme jointPositionExtreme(const RunResult& run, const Vec7& q_min, const Vec7& q_max);
// |q̇_j| / q̇_max,j (the metric max_joint_speed_ratio).
JointExtreme jointSpeedExtreme(const RunResult& run, const Vec7& qd_max);

struct WarningContext {
  Vec7 q_min_rad = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec7 q_max_rad = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec7 qd_max_rad_per_s = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec7 tau_max_Nm = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  ChecksConfig checks;
  bool saturation_clips = true;  // control.saturation: τ is clipped (else τ_cmd is applied above its limit)
  // The scenario may abandon the task: strategies reflex and stop, or relax
  // with monitor.r_abort > 0. Then an incomplete task is what was asked for.
  bool abort_requested = false;
};

// The record's warnings in the order of the list above (none: empty).
// `metrics` is computeMetrics(run, ...) of the same run (task_completed and
// the final errors are read from it).
std::vector<std::string> runWarnings(const RunResult& run, const MetricList& metrics, const WarningContext& ctx);

// The metrics max_joint_position_ratio_joint and max_joint_speed_ratio_joint
// (docs/schema.md): the joint 1..7 of the two ratios, NaN where the ratio is.
MetricList jointLimitMetrics(const RunResult& run, const WarningContext& ctx);

// The run attribute `warnings`: one line per warning, "" for none.
std::string joinWarnings(const std::vector<std::string>& warnings);

}  // namespace lwr
