#pragma once
// The per-run metrics of docs/schema.md (names are a contract), computed
// from an in-memory RunResult. Pure: no Simbody, no HDF5, no parameter files;
// the arm's limits and thresholds come in through MetricsContext.
//
// General rules:
//  - N = run.numTicks() = run.t.size(). A metric whose per-tick input series
//    does not have N rows (a recorder that left it empty) is NaN, as is a
//    metric that needs a limit the context left non-finite.
//  - A maximum over zero ticks is NaN; a count over zero ticks is 0. So an
//    empty run gives NaN everywhere except num_impacts, links_hit_mask and
//    saturated_ticks, which are 0.
//  - Contact comes from the integrator's localised contact events, not from
//    the ticks: a contact stiff enough to begin and end between two ticks
//    still counts (analysis/contact_episodes.h: link contacts, impacts, the
//    value and load rules, the row fallback for runs without contact events).
//    The rows are exact samples of accepted states: lower bounds of a peak.
//    "Without contact" below: no counted link contact; contact metrics are
//    NaN when contact cannot be judged (no contact events and no N rows of
//    penetration).
//
// Definitions and choices behind the names (docs/schema.md):
//  peak_contact_force_N      the largest normal force on a single link (not
//                            the total: it is what one link and its covering
//                            feel): max over the link contacts of their
//                            contact_peak values and row forces |F|. 0 without
//                            contact; 0 also for a contact no row sees when
//                            the events carry no values (older files).
//  impact_speed_m_per_s      contact-point speed of the peak link (context
//                            series contact_point_speed_m_per_s) at the first
//                            row of that link's contact in which it
//                            penetrates: the rows are the only source of this
//                            speed. NaN without that series, row or contact.
//  impact_speed_normal_m_per_s  normal approach speed δ̇ (> 0 approaching) at
//                            the localised onset of the peak link's contact:
//                            its contact_onset value; from the row
//                            penetration_rate at the tick above when the
//                            events carry no values.
//  first_contact_s           the earliest localised onset.
//  num_impacts               impacts (ContactEpisode): link contacts of all
//                            links merged while less than episode_merge_gap_s
//                            apart.
//  links_hit_mask            bit j-1 set when link j has a counted contact;
//                            the string attribute links_hit is linksHitString().
//  contact_impulse_Ns        (extra) ∫F_n dt of the impact holding the peak
//                            force, summed over its link contacts (their
//                            contact_loss / contact_open_at_end values).
//  total_contact_impulse_Ns  (extra) the same over every link contact of the
//                            run. Both 0 without contact, NaN when the events
//                            carry no values.
//  detection_time_s          (extra) t of the first tick with some
//                            |r_j| > r_low_j, before contact or not. Here
//                            and below r_low_j is the tick's recorded r_low
//                            (else ctx.r_low_Nm), and the test holds once it
//                            is met after the monitor's spike rejection
//                            (model/spike_filter.h: ctx.spike_filter over
//                            ctx.spike_ticks ticks).
//  detection_delay_s         detection_time_s - first_contact_s; negative for
//                            a false alarm before the first contact.
//  false_alarm_tick_fraction (extra) fraction of the free-motion ticks (no
//                            link touching at any instant of the preceding
//                            window) with some |r_j| > r_low_j; monotone in
//                            the thresholds: the false-alarm axis of an ROC.
//  contact_detection_delay_s (extra) t of the first tick at or after the
//                            first contact with some |r_j| > r_low_j, minus
//                            first_contact_s: the delay of detecting the real
//                            collision even when false alarms came before.
//  relax_time_s, abort_time_s  t of the first tick with mode 2, resp. 3.
//  rest_time_s               earliest t_k such that ‖q̇‖∞ < rest speed at every
//                            tick from k to the end; NaN if the last tick is
//                            not at rest.
//  max/final_position_error_m  ‖e_pos‖ (max over ticks, at the last tick).
//  max/final_orientation_error_rad  geodesic angle of R_dᵀR. Taken from the
//                            ZYX angles in x_d and x (R = R(φ) R_0, so
//                            R_dᵀR = R_0ᵀ R(φ_d)ᵀ R(φ) R_0 has the angle of
//                            R(φ_d)ᵀ R(φ)): exact for any φ_d and immune to
//                            the wrap of e_ori. If x or x_d is missing, from
//                            e_ori assuming φ_d = 0 (the paper's constant
//                            orientation): R(φ) with φ = -e_ori.
//  max_abs_residual_Nm       max over ticks and joints of |r_j|.
//  max_abs_torque_Nm         max over ticks and joints of |tau_j| (applied).
//  saturated_ticks           ticks with |tau_cmd_j| > tau_max_j for some j:
//                            compared with the limit rather than tau_cmd != tau
//                            so the count does not hinge on exact float copies.
//  max_joint_speed_ratio     max over ticks and joints of |q̇_j| / q̇_max_j.
//  max_joint_position_ratio  max over ticks and joints of |q_j − m_j| / h_j,
//                            m_j = (q_min_j + q_max_j)/2 the middle and h_j =
//                            (q_max_j − q_min_j)/2 the half-width of the range:
//                            0 in the middle, 1 at either limit (for limits
//                            symmetric about 0, |q_j| / q_max_j); NaN unless
//                            q_min_j < q_max_j.
//  task_completed            1 when final_position_error_m < 1 mm,
//                            final_orientation_error_rad < 1°, no tick has
//                            mode Mode::Aborted and run.status.ok(); else 0;
//                            NaN when a final error is NaN (e.g. empty run).
//  peak_contact_link         (extra) 1..7 of the peak force, NaN without a
//                            force > 0.
//  peak_contact_time_s       (extra) t of the peak force (a contact_peak event
//                            or a row), NaN without a force > 0.
//  isolation_accuracy ... contact_point_error_m  (extra) the collision
//                            pipeline's scores: analysis/pipeline_metrics.h.
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "analysis/contact_episodes.h"
#include "analysis/run_result.h"
#include "model/spike_filter.h"
#include "model/types.h"

namespace lwr {

using MetricList = std::vector<std::pair<std::string, double>>;

struct MetricsContext {
  // NaN by default so that a limit nobody filled in gives NaN metrics, not
  // plausible-looking numbers computed against uninitialised memory.
  Vec7 qd_max_rad_per_s = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec7 q_min_rad = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec7 q_max_rad = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec7 tau_max_Nm = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  // The detection thresholds for a run without the per-tick series r_low (a
  // run that has it is judged on it: dynamic thresholds, docs/schema.md).
  Vec7 r_low_Nm = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  // The monitor's spike rejection (model/spike_filter.h): m =
  // monitor.spike_ticks consecutive ticks above the thresholds, or the
  // median of the last m residuals above them (monitor.spike_filter).
  int spike_ticks = 1;
  SpikeFilterKind spike_filter = SpikeFilterKind::Consecutive;
  double episode_merge_gap_s = 0.005;   // contact episodes closer than this are one impact
  double rest_speed_rad_per_s = 0.01;   // ‖q̇‖∞ below this counts as rest
  // A detection (some |r_j| rising above r_low,j) with no contact in the
  // preceding window is a false alarm; ticks with no contact in the preceding
  // window count as free motion for the residual's RMS.
  double false_alarm_window_s = 0.05;
  // Per tick, per link: speed (m/s) of the link's material point at its
  // contact point, 0 without contact (the runner passes run.contact_point_speed);
  // nullptr, or a series without N rows, makes impact_speed_m_per_s NaN. Not owned.
  const std::vector<Vec7>* contact_point_speed_m_per_s = nullptr;
  // The observer's gain K_I (observer.K_I, 1/s): the filter of the
  // identification score against the filtered force (analysis/pipeline_metrics.h).
  Vec7 observer_K_I_per_s = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());
  // The scenario's labels (obstacle.N.intentional): obstacle i's contacts are
  // intentional; the truth of classification_accuracy (analysis/pipeline_metrics.h).
  std::array<bool, kMaxObstacles> obstacle_intentional{};
};

// The context with the default detection thresholds r_low = 1 % of τ_max
// (docs/design.md sec. 7).
MetricsContext makeMetricsContext(const Vec7& qd_max_rad_per_s, const Vec7& q_min_rad, const Vec7& q_max_rad,
                                  const Vec7& tau_max_Nm);

// Rotation angle in [0, π] of R = Rz(φ1) Ry(φ2) Rx(φ3), φ = (φ1, φ2, φ3).
// Via the quaternion, 2·atan2(|v|, |w|): accurate near 0 and π, where
// acos((trace R − 1)/2) loses half the digits.
double geodesicAngleFromZYX(const Vec3& phi);
// Rotation angle of R(φ_a)ᵀ R(φ_b) for ZYX angles φ_a, φ_b.
double geodesicAngleBetweenZYX(const Vec3& phi_a, const Vec3& phi_b);

// Every metric of docs/schema.md plus the extras listed above, in a fixed
// order (the original metrics first, extras last; docs/schema.md).
MetricList computeMetrics(const RunResult& run, const MetricsContext& ctx);

// The value stored under name; NaN if there is none.
double metricValue(const MetricList& metrics, const std::string& name);

}  // namespace lwr
