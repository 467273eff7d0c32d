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
//  - Contact is tick-based: tick k is "in contact" when some link has
//    penetration > 0 at t_k. At 1 kHz this resolves the Hunt-Crossley impacts
//    of the paper's scenario (tens of ms long); the integrator's localised
//    onset/loss instants stay in run.events for whoever needs them exactly.
//
// Definitions and choices behind the names (docs/schema.md):
//  peak_contact_force_N      max over ticks and links of |contact_force[k][j]|
//                            (the largest force on a single link, not the
//                            total: it is what one link and its covering
//                            feel). 0 for a run without contact.
//  impact_speed_m_per_s      contact-point speed of the peak link (context
//                            series contact_point_speed_m_per_s) at the first
//                            tick of the peak's episode at which that link
//                            penetrates. NaN without that series or contact.
//  impact_speed_normal_m_per_s  penetration_rate (δ̇ > 0 approaching) of the
//                            peak link at that same tick.
//  first_contact_s           t of the first tick in contact.
//  num_impacts               contact episodes (all links together, see
//                            contactEpisodes) after merging short gaps.
//  links_hit_mask            bit j-1 set when link j ever penetrates; the
//                            string attribute links_hit is linksHitString().
//  detection_time_s          (extra) t of the first tick with some
//                            |r_j| > r_low_j, before contact or not.
//  detection_delay_s         detection_time_s - first_contact_s; negative for
//                            a false alarm before the first contact.
//  false_alarm_tick_fraction (extra) fraction of the free-motion ticks (no
//                            contact in the preceding window) with some
//                            |r_j| > r_low_j; monotone in the thresholds, so
//                            it is the false-alarm axis of an ROC curve.
//  contact_detection_delay_s (extra) t of the first tick at or after the
//                            first contact with some |r_j| > r_low_j, minus
//                            first_contact_s: the delay of detecting the real
//                            collision even when false alarms came before
//                            (0 when r is already above r_low at contact).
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
//  peak_contact_link         (extra) 1..7 of the peak force, NaN without contact.
//  peak_contact_time_s       (extra) t of the peak force, NaN without contact.
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "analysis/run_result.h"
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
  Vec7 r_low_Nm = Vec7::Constant(std::numeric_limits<double>::quiet_NaN());  // detection thresholds
  double episode_merge_gap_s = 0.005;   // contact episodes closer than this are one impact
  double rest_speed_rad_per_s = 0.01;   // ‖q̇‖∞ below this counts as rest
  // A detection (some |r_j| rising above r_low,j) with no contact in the
  // preceding window is a false alarm; ticks with no contact in the preceding
  // window count as free motion for the residual's RMS.
  double false_alarm_window_s = 0.05;
  // Per tick, per link: speed (m/s) of the link's material point at its
  // contact point, 0 without contact. Not in RunResult (yet); nullptr, or a
  // series without N rows, makes impact_speed_m_per_s NaN. Not owned.
  const std::vector<Vec7>* contact_point_speed_m_per_s = nullptr;
};

// The context with the default detection thresholds r_low = 1 % of τ_max
// (docs/design.md sec. 7).
MetricsContext makeMetricsContext(const Vec7& qd_max_rad_per_s, const Vec7& q_min_rad, const Vec7& q_max_rad,
                                  const Vec7& tau_max_Nm);

// One contact episode over all links together: from the first tick at which
// some link penetrates to the first tick at which none does.
struct ContactEpisode {
  std::size_t onset_tick = 0;            // first tick in contact
  std::size_t loss_tick = 0;             // first tick after it with no contact; N if the run ends in contact
  std::size_t peak_tick = 0;             // tick of the largest per-link |force| within the episode
  int peak_link = 0;                     // 1..7 of that force (0 if contact_force is missing)
  double peak_force_N = 0.0;             // NaN if contact_force is missing
  std::size_t peak_link_onset_tick = 0;  // first tick of the episode at which peak_link penetrates
  unsigned links_mask = 0;               // bit j-1 for every link j penetrating in the episode
};

// The episodes of a run in time order. Two consecutive episodes whose gap
// t[next.onset_tick] - t[prev.loss_tick] (the time spent out of contact as
// seen by the ticks) is < merge_gap_s are merged into one. Empty if
// run.penetration does not have N rows.
std::vector<ContactEpisode> contactEpisodes(const RunResult& run, double merge_gap_s);

// Bit j-1 set for every link j that penetrates at some tick.
unsigned linksHitMask(const RunResult& run);
// The links of linksHitMask, ascending, comma-separated ("4,5"); "" if none.
std::string linksHitString(const RunResult& run);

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
