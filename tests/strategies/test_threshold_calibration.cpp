// The threshold fit (strategies/threshold_calibration.h): NNLS against an
// enumeration of every active set, exact recovery of a nonnegative law, the
// envelope covering every tick with one tick on it, the static fit as the
// safety factor times the largest excess, and the thresholds it gives.
#include <gtest/gtest.h>

#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <random>

#include "strategies/threshold_calibration.h"

namespace lwr {
namespace {

// min ‖A x − y‖² over x >= 0 by brute force: the best nonnegative
// unconstrained least-squares solution over every subset of the columns.
Eigen::VectorXd bruteForceNnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& y) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd best = Eigen::VectorXd::Zero(n);
  double best_cost = y.squaredNorm();
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < n; ++j)
      if (mask & (1 << j)) cols.push_back(j);
    Eigen::MatrixXd As(A.rows(), static_cast<Eigen::Index>(cols.size()));
    for (std::size_t i = 0; i < cols.size(); ++i) As.col(static_cast<Eigen::Index>(i)) = A.col(cols[i]);
    const Eigen::VectorXd z = As.colPivHouseholderQr().solve(y);
    if (z.minCoeff() < 0.0) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < cols.size(); ++i) x[cols[i]] = z[static_cast<Eigen::Index>(i)];
    const double cost = (A * x - y).squaredNorm();
    if (cost < best_cost) best_cost = cost, best = x;
  }
  return best;
}

TEST(Nnls, MatchesEveryActiveSetEnumerated) {
  std::mt19937_64 g(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::MatrixXd A(40, 4);
    Eigen::VectorXd y(40);
    for (Eigen::Index k = 0; k < 40; ++k) {
      A(k, 0) = 1.0;
      for (int j = 1; j < 4; ++j) A(k, j) = std::abs(n(g)) * std::pow(10.0, j - 2);  // mixed scales
      y[k] = n(g) + 0.5 * A(k, 1) - 0.8 * A(k, 2) * (trial % 2) + 2.0 * A(k, 3);
    }
    const Eigen::VectorXd x = nonNegativeLeastSquares(A, y), ref = bruteForceNnls(A, y);
    ASSERT_GE(x.minCoeff(), 0.0) << trial;
    EXPECT_NEAR((A * x - y).squaredNorm(), (A * ref - y).squaredNorm(), 1e-9 * y.squaredNorm()) << trial;
    EXPECT_LT((x - ref).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, ref.cwiseAbs().maxCoeff())) << trial;
  }
}

TEST(Nnls, ZeroColumnGetsZero) {
  Eigen::MatrixXd A(3, 2);
  A << 1, 0, 2, 0, 3, 0;
  Eigen::VectorXd y(3);
  y << 2, 4, 6;
  const Eigen::VectorXd x = nonNegativeLeastSquares(A, y);
  EXPECT_NEAR(x[0], 2.0, 1e-12);
  EXPECT_EQ(x[1], 0.0);
}

// Ticks of a synthetic free motion whose residual follows a known law.
struct Synthetic {
  std::vector<Vec7> r;
  std::vector<ThresholdInputs> in;
};

Synthetic synthetic(double noise) {
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Synthetic s;
  for (int k = 0; k < 500; ++k) {
    const double t = 1e-3 * k;
    ThresholdInputs in;
    for (int j = 0; j < kNumJoints; ++j) {
      in.qd[j] = std::sin(3.0 * t + j);
      in.qdd_ref[j] = 10.0 * std::cos(5.0 * t + 2 * j);
      in.tau_model[j] = 20.0 * std::sin(2.0 * t + 0.5 * j) + 5.0;
    }
    // |r_j| = 0.05 + 0.2|q̇| + 0.01|q̈| + 0.1|τ| on joint j (+ noise), sign alternating.
    Vec7 r;
    for (int j = 0; j < kNumJoints; ++j)
      r[j] = (k % 2 ? 1.0 : -1.0) * (0.05 + 0.2 * std::abs(in.qd[j]) + 0.01 * std::abs(in.qdd_ref[j]) +
                                     0.1 * std::abs(in.tau_model[j]) + noise * (1.0 + u(g)));
    s.r.push_back(r);
    s.in.push_back(in);
  }
  return s;
}

ThresholdFit fitOf(const Synthetic& s, CalibrationKind kind, double safety, const MonitorConfig& given = {}) {
  ThresholdCalibration cal(kind, given);
  for (std::size_t k = 0; k < s.r.size(); ++k) cal.add(s.r[k], s.in[k]);
  EXPECT_EQ(cal.ticks(), s.r.size());
  return cal.fit(safety);
}

TEST(ThresholdCalibration, RecoversAnExactLaw) {
  const ThresholdFit f = fitOf(synthetic(0.0), CalibrationKind::Dynamic, 1.0);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(f.r0[j], 0.05, 1e-9) << j;
    EXPECT_NEAR(f.a[j], 0.2, 1e-9) << j;
    EXPECT_NEAR(f.b[j], 0.01, 1e-9) << j;
    EXPECT_NEAR(f.c[j], 0.1, 1e-9) << j;
    EXPECT_LT(f.rms_residual[j], 1e-9) << j;
  }
}

// With noise the envelope lies on or above every tick and touches one.
TEST(ThresholdCalibration, EnvelopeCoversEveryTickAndTouchesOne) {
  const Synthetic s = synthetic(0.02);
  const ThresholdFit f = fitOf(s, CalibrationKind::Dynamic, 1.0);
  for (int j = 0; j < kNumJoints; ++j) {
    double worst = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < s.r.size(); ++k) {
      const ThresholdInputs& in = s.in[k];
      const double e = f.r0[j] + f.a[j] * std::abs(in.qd[j]) + f.b[j] * std::abs(in.qdd_ref[j]) +
                       f.c[j] * std::abs(in.tau_model[j]);
      worst = std::max(worst, std::abs(s.r[k][j]) - e);
    }
    EXPECT_NEAR(worst, 0.0, 1e-12) << "joint " << j + 1;
    EXPECT_GT(f.shift[j], 0.0);
    EXPECT_NEAR(f.c[j], 0.1, 0.01) << "joint " << j + 1;
  }
  // The thresholds: the envelope times s, r_low_scale and the rest kept.
  MonitorConfig given;
  given.r_low_scale = 0.7;
  given.r_relax = 42.0;
  const ThresholdFit f2 = fitOf(s, CalibrationKind::Dynamic, 2.0);
  const MonitorConfig m = calibratedMonitor(given, f2);
  EXPECT_EQ(m.r_low, 2.0 * f2.r0);
  EXPECT_EQ(m.r_low_qd, 2.0 * f2.a);
  EXPECT_EQ(m.r_low_qdd, 2.0 * f2.b);
  EXPECT_EQ(m.r_low_tau, 2.0 * f2.c);
  EXPECT_EQ(m.r_low_scale, 0.7);
  EXPECT_EQ(m.r_relax, 42.0);
  EXPECT_EQ(f2.r0, f.r0);  // s does not change the fit
}

TEST(ThresholdCalibration, StaticIsTheLargestExcessOverTheGivenTerms) {
  const Synthetic s = synthetic(0.02);
  MonitorConfig given;
  given.r_low_tau = Vec7::Constant(0.1);
  for (const MonitorConfig& m : {MonitorConfig{}, given}) {
    const ThresholdFit f = fitOf(s, CalibrationKind::Static, 1.5, m);
    for (int j = 0; j < kNumJoints; ++j) {
      double most = 0.0;
      for (std::size_t k = 0; k < s.r.size(); ++k)
        most = std::max(most, std::abs(s.r[k][j]) - m.r_low_tau[j] * std::abs(s.in[k].tau_model[j]));
      EXPECT_NEAR(f.r0[j], most, 1e-12) << j;
      EXPECT_EQ(f.a[j] + f.b[j] + f.c[j], 0.0);
    }
    const MonitorConfig out = calibratedMonitor(m, f);
    EXPECT_EQ(out.r_low, 1.5 * f.r0);
    EXPECT_EQ(out.r_low_tau, m.r_low_tau);  // given terms kept, unscaled
  }
}

TEST(ThresholdCalibration, FloorAndBadInput) {
  Synthetic s;
  s.r.assign(10, Vec7::Zero());
  s.in.assign(10, ThresholdInputs{});
  const ThresholdFit f = fitOf(s, CalibrationKind::Dynamic, 1.0);
  EXPECT_EQ(f.r0, Vec7::Constant(kMinCalibratedR0_Nm));
  ThresholdCalibration empty(CalibrationKind::Dynamic, MonitorConfig{});
  EXPECT_THROW(empty.fit(2.0), std::invalid_argument);
  ThresholdCalibration one(CalibrationKind::Static, MonitorConfig{});
  one.add(Vec7::Ones(), ThresholdInputs{});
  EXPECT_THROW(one.fit(0.5), std::invalid_argument);
  EXPECT_THROW(calibrationKind("off"), std::invalid_argument);
}

}  // namespace
}  // namespace lwr
