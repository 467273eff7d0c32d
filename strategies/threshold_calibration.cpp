#include "strategies/threshold_calibration.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lwr {

CalibrationKind calibrationKind(const std::string& name) {
  if (name == "static") return CalibrationKind::Static;
  if (name == "dynamic") return CalibrationKind::Dynamic;
  throw std::invalid_argument("monitor.calibration: '" + name + "' is no fit; allowed: static | dynamic");
}

namespace {

// The least-squares solution on the passive set P (the other entries 0):
// (A_Pᵀ A_P) z_P = A_Pᵀ y, from the normal equations G = AᵀA, h = Aᵀy.
Eigen::VectorXd passiveSolve(const Eigen::MatrixXd& G, const Eigen::VectorXd& h, const std::vector<bool>& P) {
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < G.rows(); ++i)
    if (P[static_cast<std::size_t>(i)]) idx.push_back(i);
  const auto n = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd Gp(n, n);
  Eigen::VectorXd hp(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    hp[i] = h[idx[i]];
    for (Eigen::Index j = 0; j < n; ++j) Gp(i, j) = G(idx[i], idx[j]);
  }
  const Eigen::VectorXd zp = Gp.ldlt().solve(hp);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(G.rows());
  for (Eigen::Index i = 0; i < n; ++i) z[idx[i]] = zp[i];
  return z;
}

}  // namespace

Eigen::VectorXd nonNegativeLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& y) {
  const Eigen::Index n = A.cols();
  // Unit-norm columns: the regressors differ by orders of magnitude (1, rad/s, rad/s², N·m).
  Eigen::VectorXd norm = A.colwise().norm().transpose();
  Eigen::MatrixXd As = A;
  for (Eigen::Index j = 0; j < n; ++j) As.col(j) /= norm[j] > 0.0 ? norm[j] : 1.0;
  const Eigen::MatrixXd G = As.transpose() * As;
  const Eigen::VectorXd h = As.transpose() * y;
  const double tol = 1e-12 * std::max(1.0, h.cwiseAbs().maxCoeff());
  std::vector<bool> P(static_cast<std::size_t>(n), false);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int outer = 0; outer < 3 * static_cast<int>(n) + 3; ++outer) {
    const Eigen::VectorXd w = h - G * x;  // the negative gradient
    Eigen::Index t = -1;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!P[static_cast<std::size_t>(j)] && norm[j] > 0.0 && w[j] > tol && (t < 0 || w[j] > w[t])) t = j;
    if (t < 0) break;  // Kuhn-Tucker conditions hold
    P[static_cast<std::size_t>(t)] = true;
    for (int inner = 0; inner <= static_cast<int>(n); ++inner) {
      const Eigen::VectorXd z = passiveSolve(G, h, P);
      bool feasible = true;
      double alpha = 1.0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (P[static_cast<std::size_t>(j)] && z[j] <= 0.0) {
          feasible = false;
          alpha = std::min(alpha, x[j] / (x[j] - z[j]));
        }
      if (feasible) {
        x = z;
        break;
      }
      x += alpha * (z - x);
      for (Eigen::Index j = 0; j < n; ++j)
        if (P[static_cast<std::size_t>(j)] && x[j] <= tol) P[static_cast<std::size_t>(j)] = false, x[j] = 0.0;
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) x[j] = norm[j] > 0.0 ? std::max(0.0, x[j]) / norm[j] : 0.0;
  return x;
}

ThresholdCalibration::ThresholdCalibration(CalibrationKind kind, const MonitorConfig& given)
    : kind_(kind), given_(given) {}

void ThresholdCalibration::add(const Vec7& r, const ThresholdInputs& in) {
  r_.push_back(r);
  in_.push_back(in);
}

ThresholdFit ThresholdCalibration::fit(double safety) const {
  if (r_.empty()) throw std::invalid_argument("monitor.calibration: the calibration run has no tick to fit");
  if (!(safety >= 1.0)) throw std::invalid_argument("monitor.calibration_safety: must be >= 1");
  const auto N = static_cast<Eigen::Index>(r_.size());
  const bool dyn = kind_ == CalibrationKind::Dynamic;
  ThresholdFit f;
  f.safety = safety;
  f.ticks = r_.size();
  f.kind = kind_;
  for (int j = 0; j < kNumJoints; ++j) {
    Eigen::MatrixXd X(N, dyn ? 4 : 1);
    Eigen::VectorXd y(N);
    for (Eigen::Index k = 0; k < N; ++k) {
      const ThresholdInputs& in = in_[static_cast<std::size_t>(k)];
      const double qd = std::abs(in.qd[j]), qdd = std::abs(in.qdd_ref[j]), tau = std::abs(in.tau_model[j]);
      const double r = std::abs(r_[static_cast<std::size_t>(k)][j]);
      f.max_abs_r[j] = std::max(f.max_abs_r[j], r);
      X(k, 0) = 1.0;
      if (dyn) {
        X(k, 1) = qd, X(k, 2) = qdd, X(k, 3) = tau;
        y[k] = r;
      } else {  // the given terms stay; r0 covers the rest
        y[k] = r - (given_.r_low_qd[j] * qd + given_.r_low_qdd[j] * qdd + given_.r_low_tau[j] * tau);
      }
    }
    const Eigen::VectorXd theta = nonNegativeLeastSquares(X, y);
    const Eigen::VectorXd e = y - X * theta;
    f.rms_residual[j] = std::sqrt(e.squaredNorm() / static_cast<double>(N));
    f.shift[j] = std::max(0.0, e.maxCoeff());
    f.r0[j] = std::max(kMinCalibratedR0_Nm, theta[0] + f.shift[j]);
    if (dyn) f.a[j] = theta[1], f.b[j] = theta[2], f.c[j] = theta[3];
  }
  return f;
}

MonitorConfig calibratedMonitor(const MonitorConfig& given, const ThresholdFit& fit) {
  MonitorConfig m = given;
  m.r_low = fit.safety * fit.r0;
  if (fit.kind == CalibrationKind::Dynamic) {
    m.r_low_qd = fit.safety * fit.a;
    m.r_low_qdd = fit.safety * fit.b;
    m.r_low_tau = fit.safety * fit.c;
  }
  return m;
}

}  // namespace lwr
