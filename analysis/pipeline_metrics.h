#pragma once
// The scores of the collision pipeline (strategies/collision_pipeline.h,
// docs/pipeline.md "Scores"), from the record: its estimates (isolated_link,
// force_estimate, contact_point_estimate) against the ground truth of the
// contact model (contact_force, contact_point, tau_ext). Per tick k:
//  - in contact: some link with contact_force ≠ 0; the true link is the most
//    distal such link (a two-link contact counts as right when the estimate
//    is the more distal one), F and p its force and point;
//  - unobservable: in contact but ‖tau_ext‖∞ <= 1e-6 m · Σ_j ‖F_j‖, a contact
//    whose joint torques vanish (a force through joint 1's axis on link 1):
//    no residual can see it; counted apart, never scored;
//  - scored: in contact, observable and detected (the monitor's test after its
//    spike rejection, the metrics' detection series).
// Metrics (all NaN for a run without rows or when a series lacks rows; the
// shares and quantiles NaN when no tick is scored):
//  isolation_accuracy              share of the scored ticks with isolated_link = true link
//  isolation_ticks                 scored ticks (count)
//  unobservable_contact_ticks      in-contact ticks that are unobservable (count)
//  identification_error_median, identification_error_p90
//                                  of ‖F̂ − F‖/‖F‖ over the scored ticks with an estimate
//  identification_error_filtered_median, identification_error_filtered_p90
//                                  of ‖F̂ − F_f‖/‖F_f‖: F_f the true link's force
//                                  through the observer's first-order filter,
//                                  F_f,k = d F_f,k−1 + (1 − d)(F_k−1 + F_k)/2,
//                                  d = exp(−K̄_I Δt), K̄_I the mean of observer.K_I
//                                  (r lags τ_ext so; only this isolates the estimator's error)
//  contact_point_error_m           median ‖p̂ − p‖ over the scored ticks with an estimate
//  classification_accuracy         share of the scored ticks whose contact_class is the
//                                  scenario's label: 2 (intentional) when every obstacle
//                                  touching at that tick is labelled intentional
//                                  (ctx.obstacle_intentional), else 1 (accidental)
//  true_link_mode, isolated_link_mode
//                                  the most frequent true link and isolated_link (0..7)
//                                  over the scored ticks, the lower on a tie (one case of
//                                  the pipeline study's confusion matrix)
// Quantiles: linear interpolation between order statistics (numpy's default).
#include <vector>

#include "analysis/metrics.h"

namespace lwr {

// `detect`: the detection test per tick (empty: not judged, the scores NaN).
MetricList pipelineMetrics(const RunResult& run, const MetricsContext& ctx, const std::vector<bool>& detect);

// The q-quantile (0 <= q <= 1) of v by linear interpolation; NaN when v is empty.
double linearQuantile(std::vector<double> v, double q);

}  // namespace lwr
