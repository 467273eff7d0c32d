#pragma once
// Thresholds fitted to a collision-free run (docs/design.md sec. 5,
// "Calibration"): per joint j an upper envelope of the free-motion residual,
//
//   |r_j| ≤ e_j(t) = r0,j + a_j |q̇_j| + b_j |q̈_ref,j| + c_j |τ_model,j|,
//
// in two steps. (1) The shape: the nonnegative least-squares fit (Lawson and
// Hanson's active-set NNLS on the normal equations, columns scaled to unit
// norm) of |r_j| on the regressors [1, |q̇_j|, |q̈_ref,j|, |τ_model,j|] over
// every tick: θ = argmin ‖X θ − |r_j|‖² subject to θ ≥ 0, since a negative
// coefficient would lower the threshold below r0 as the motion grows.
// (2) The level: r0 is raised by the largest excess max_k(|r_j,k| − X_k θ),
// so that the envelope covers every calibration tick. The thresholds are then
// the envelope times the safety factor s: r_low,j = s r0,j, and s a_j, s b_j,
// s c_j. `Static` fits r0 alone (X = [1]) on |r_j| minus the given terms
// a|q̇| + b|q̈_ref| + c|τ_model| (kept unscaled): r0,j = s max_k of that.
// Least squares keeps the fit unique and deterministic (fixed column order);
// the max shift turns the mean trend into an envelope without a linear
// program, at the price of one tick deciding the level (s covers the rest).
#include <cstddef>
#include <string>
#include <vector>

#include "model/types.h"
#include "strategies/collision_monitor.h"
#include "strategies/monitor_config.h"

namespace lwr {

enum class CalibrationKind { Static, Dynamic };

// "static" or "dynamic" (monitor.calibration); throws std::invalid_argument
// naming the option otherwise ("off" is no calibration).
CalibrationKind calibrationKind(const std::string& name);

// The smallest r0 the fit gives (N*m): a joint whose free-motion residual is
// 0 still needs a threshold > 0 (monitor.r_low > 0).
inline constexpr double kMinCalibratedR0_Nm = 1e-6;

struct ThresholdFit {
  Vec7 r0 = Vec7::Zero();  // N*m: the envelope's constant, after the shift, before s
  Vec7 a = Vec7::Zero();   // N*m*s/rad: on |q̇_j|, before s
  Vec7 b = Vec7::Zero();   // N*m*s^2/rad: on |q̈_ref,j|, before s
  Vec7 c = Vec7::Zero();   // -: on |τ_model,j|, before s
  Vec7 rms_residual = Vec7::Zero();  // N*m: RMS of |r_j| − X θ of the least-squares step
  Vec7 shift = Vec7::Zero();         // N*m: max excess added to r0 (>= 0)
  Vec7 max_abs_r = Vec7::Zero();     // N*m: max |r_j| over the ticks
  double safety = 1.0;
  std::size_t ticks = 0;
  CalibrationKind kind = CalibrationKind::Dynamic;
};

// Nonnegative least squares min ‖A x − y‖², x ≥ 0 (Lawson-Hanson), for the
// few columns of a calibration; zero columns get x = 0. Deterministic.
Eigen::VectorXd nonNegativeLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& y);

class ThresholdCalibration {
 public:
  // `given` supplies a, b, c for a Static fit (and nothing else).
  ThresholdCalibration(CalibrationKind kind, const MonitorConfig& given);

  // One free-motion tick: the residual and what the thresholds follow.
  void add(const Vec7& r, const ThresholdInputs& in);
  std::size_t ticks() const { return r_.size(); }

  // The fit with safety factor s >= 1. Throws std::invalid_argument without ticks.
  ThresholdFit fit(double safety) const;

 private:
  CalibrationKind kind_;
  MonitorConfig given_;
  std::vector<Vec7> r_;
  std::vector<ThresholdInputs> in_;
};

// `given` with the fitted thresholds (docs/design.md sec. 5): r_low = s r0;
// Dynamic also r_low_qd = s a, r_low_qdd = s b, r_low_tau = s c. Every other
// field (r_low_scale, r_relax, the spike filter, calibration) is kept.
MonitorConfig calibratedMonitor(const MonitorConfig& given, const ThresholdFit& fit);

}  // namespace lwr
