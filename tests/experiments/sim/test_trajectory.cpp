// The reference of De Luca & Ferrajoli 2008, sec. VI: a C² arc-length profile
// with a trapezoidal acceleration, and the straight line built on it. The
// profile is checked against its own definition (end states, continuity,
// derivative consistency, peak values) rather than against stored numbers,
// for the paper's fractions and for others.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/scenario/scenario.h"
#include "experiments/sim/trajectory.h"

namespace lwr {
namespace {

constexpr double kL = 0.89;  // paper, sec. VI
constexpr double kT = 0.9;

struct Fractions {
  double ramp, cruise;
};

// The default (1/3, 0), the triangular acceleration, a short and a long ramp,
// and cruises of several lengths.
const std::vector<Fractions>& fractionCases() {
  static const std::vector<Fractions> cases = {{1.0 / 3.0, 0.0}, {0.5, 0.0},  {0.1, 0.0},  {0.25, 0.2},
                                               {0.5, 0.5},       {0.05, 0.9}, {0.4, 0.05}, {1.0 / 3.0, 0.3}};
  return cases;
}

std::string label(const Fractions& f) {
  return "ramp_fraction = " + std::to_string(f.ramp) + ", cruise_fraction = " + std::to_string(f.cruise);
}

TEST(TrapezoidalAccelerationProfile, StartsAndEndsAtRest) {
  for (const Fractions& f : fractionCases()) {
    SCOPED_TRACE(label(f));
    const TrapezoidalAccelerationProfile p(kL, kT, f.ramp, f.cruise);
    EXPECT_EQ(p.duration(), kT);
    for (double t : {0.0, -0.05}) {
      const ProfileSample a = p.at(t);
      EXPECT_NEAR(a.s_m, 0.0, 1e-12);
      EXPECT_NEAR(a.sd_m_per_s, 0.0, 1e-12);
      EXPECT_NEAR(a.sdd_m_per_s2, 0.0, 1e-12);
    }
    for (double t : {kT, kT + 0.05}) {
      const ProfileSample b = p.at(t);
      EXPECT_NEAR(b.s_m, kL, 1e-12);
      EXPECT_NEAR(b.sd_m_per_s, 0.0, 1e-12);
      EXPECT_NEAR(b.sdd_m_per_s2, 0.0, 1e-12);
    }
    // The limits from inside the motion, not only the rest branches of at().
    const ProfileSample a = p.at(1e-12), b = p.at(kT - 1e-12);
    EXPECT_NEAR(a.s_m, 0.0, 1e-12);
    EXPECT_NEAR(a.sd_m_per_s, 0.0, 1e-12);
    const double tol_a = 2e-12 * p.maxJerk();  // s̈ grows as J t from the ends
    EXPECT_NEAR(a.sdd_m_per_s2, 0.0, tol_a);
    EXPECT_NEAR(b.s_m, kL, 1e-12);
    EXPECT_NEAR(b.sd_m_per_s, 0.0, 1e-12);
    EXPECT_NEAR(b.sdd_m_per_s2, 0.0, tol_a);
  }
}

TEST(TrapezoidalAccelerationProfile, IsMonotoneAndPointSymmetric) {
  // s(T - t) = L - s(t): the deceleration phase mirrors the acceleration phase.
  for (const Fractions& f : fractionCases()) {
    SCOPED_TRACE(label(f));
    const TrapezoidalAccelerationProfile p(kL, kT, f.ramp, f.cruise);
    const int n = 2000;
    for (int i = 0; i <= n; ++i) {
      const double t = kT * i / n;
      const ProfileSample a = p.at(t), b = p.at(kT - t);
      ASSERT_GE(a.sd_m_per_s, 0.0) << "t = " << t;
      ASSERT_GE(a.s_m, 0.0);
      ASSERT_LE(a.s_m, kL);
      ASSERT_NEAR(a.s_m, kL - b.s_m, 1e-13) << "t = " << t;
      ASSERT_NEAR(a.sd_m_per_s, b.sd_m_per_s, 1e-12) << "t = " << t;
      ASSERT_NEAR(a.sdd_m_per_s2, -b.sdd_m_per_s2, 1e-10) << "t = " << t;
    }
  }
}

TEST(TrapezoidalAccelerationProfile, DefaultSegmentBoundaries) {
  // τ = T_a / 3 = 0.15 s; no cruise, so the two ramps down around T/2 are one
  // segment of jerk -J and T/2 is not a boundary.
  const TrapezoidalAccelerationProfile p(kL, kT, 1.0 / 3.0, 0.0);
  const std::vector<double> expected = {0.0, 0.15, 0.30, 0.60, 0.75, 0.90};
  const std::vector<double> b = p.segmentBoundaries();
  ASSERT_EQ(b.size(), expected.size());
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i], expected[i], 1e-15) << "boundary " << i;

  // Triangular acceleration without cruise: 0, τ, 3τ, T with τ = T/4.
  const std::vector<double> tri = TrapezoidalAccelerationProfile(kL, kT, 0.5, 0.0).segmentBoundaries();
  ASSERT_EQ(tri.size(), 4u);
  EXPECT_NEAR(tri[1], 0.225, 1e-15);
  EXPECT_NEAR(tri[2], 0.675, 1e-15);

  // With a cruise of 0.2 T: T_a = 0.36, τ = 0.09; every piece has its own jerk.
  const std::vector<double> cr = TrapezoidalAccelerationProfile(kL, kT, 0.25, 0.2).segmentBoundaries();
  const std::vector<double> cr_expected = {0.0, 0.09, 0.27, 0.36, 0.54, 0.63, 0.81, 0.90};
  ASSERT_EQ(cr.size(), cr_expected.size());
  for (std::size_t i = 0; i < cr.size(); ++i) EXPECT_NEAR(cr[i], cr_expected[i], 1e-15) << "boundary " << i;
}

// Central difference of f at t with step h.
double centralDifference(const std::function<double(double)>& f, double t, double h) {
  return (f(t + h) - f(t - h)) / (2.0 * h);
}

TEST(TrapezoidalAccelerationProfile, JerkIsPiecewiseConstantBetweenBoundaries) {
  // s̈ is piecewise linear, so a central difference of it inside a segment is
  // the jerk to rounding: it must be one of {0, ±J}, constant within each
  // segment and different across each interior boundary.
  for (const Fractions& f : fractionCases()) {
    SCOPED_TRACE(label(f));
    const TrapezoidalAccelerationProfile p(kL, kT, f.ramp, f.cruise);
    const double J = p.maxJerk();
    const auto acc = [&](double t) { return p.at(t).sdd_m_per_s2; };
    std::vector<double> b = p.segmentBoundaries();
    b.insert(b.begin(), -0.05);  // rest before
    b.push_back(kT + 0.05);      // rest after
    double previous = std::nan("");
    for (std::size_t k = 0; k + 1 < b.size(); ++k) {
      const double w = b[k + 1] - b[k];
      const double h = 1e-4 * w;
      const double jerk = centralDifference(acc, b[k] + 0.5 * w, h);
      const double tol = 1e-7 * J;
      ASSERT_TRUE(std::abs(jerk) < tol || std::abs(std::abs(jerk) - J) < tol) << "segment " << k << ": " << jerk;
      for (double x : {0.1, 0.3, 0.7, 0.9})
        ASSERT_NEAR(centralDifference(acc, b[k] + x * w, h), jerk, tol) << "segment " << k << " at " << x;
      if (k > 0) {
        ASSERT_GT(std::abs(jerk - previous), 0.5 * J) << "jerk does not change at " << b[k];
      }
      previous = jerk;
    }
  }
}

TEST(TrapezoidalAccelerationProfile, IsC2AtEverySegmentBoundary) {
  constexpr double eps = 1e-9;
  for (const Fractions& f : fractionCases()) {
    SCOPED_TRACE(label(f));
    const TrapezoidalAccelerationProfile p(kL, kT, f.ramp, f.cruise);
    // Across 2ε the jump of s is bounded by 2ε v_max, of ṡ by 2ε a_max, of s̈
    // by 2ε J_max; a discontinuity would show as a jump independent of ε.
    // The small absolute terms cover rounding in values of order L, v_max, a_max.
    const double tol_s = 2.0 * eps * p.maxSpeed() * (1.0 + 1e-6) + 1e-15;
    const double tol_v = 2.0 * eps * p.maxAcceleration() * (1.0 + 1e-6) + 1e-14;
    const double tol_a = 2.0 * eps * p.maxJerk() * (1.0 + 1e-6) + 1e-13;
    for (double b : p.segmentBoundaries()) {
      const ProfileSample l = p.at(b - eps), r = p.at(b + eps);
      EXPECT_LE(std::abs(r.s_m - l.s_m), tol_s) << "s at t = " << b;
      EXPECT_LE(std::abs(r.sd_m_per_s - l.sd_m_per_s), tol_v) << "ṡ at t = " << b;
      EXPECT_LE(std::abs(r.sdd_m_per_s2 - l.sdd_m_per_s2), tol_a) << "s̈ at t = " << b;
    }
    // T/2 (no cruise) and the cruise ends are internal segment starts too.
    const double Ta = 0.5 * (1.0 - f.cruise) * kT;
    for (double b : {Ta, kT - Ta}) {
      const ProfileSample l = p.at(b - eps), r = p.at(b + eps);
      EXPECT_LE(std::abs(r.s_m - l.s_m), tol_s) << "s at t = " << b;
      EXPECT_LE(std::abs(r.sd_m_per_s - l.sd_m_per_s), tol_v) << "ṡ at t = " << b;
      EXPECT_LE(std::abs(r.sdd_m_per_s2 - l.sdd_m_per_s2), tol_a) << "s̈ at t = " << b;
    }
  }
}

TEST(TrapezoidalAccelerationProfile, DerivativesMatchCentralDifferences) {
  constexpr double h = 1e-6;
  std::mt19937_64 rng(20081013u);  // fixed seed: failures reproduce
  for (const Fractions& f : fractionCases()) {
    SCOPED_TRACE(label(f));
    const TrapezoidalAccelerationProfile p(kL, kT, f.ramp, f.cruise);
    const auto pos = [&](double t) { return p.at(t).s_m; };
    const auto vel = [&](double t) { return p.at(t).sd_m_per_s; };
    const std::vector<double> b = p.segmentBoundaries();
    std::uniform_real_distribution<double> time(-0.05, kT + 0.05);  // rests included
    int checked = 0;
    while (checked < 500) {
      const double t = time(rng);
      // Across a boundary the difference of ṡ sees the jump of the jerk
      // (error ~ h J); elsewhere the pieces are polynomials of degree ≤ 3 and
      // the differences are exact up to h² J / 6 and rounding ~ 1e-16 / h.
      if (std::any_of(b.begin(), b.end(), [&](double x) { return std::abs(t - x) < 2.0 * h; })) continue;
      ++checked;
      const ProfileSample s = p.at(t);
      ASSERT_NEAR(s.sd_m_per_s, centralDifference(pos, t, h), 1e-8 * p.maxSpeed() + h * h * p.maxJerk())
          << "t = " << t;
      ASSERT_NEAR(s.sdd_m_per_s2, centralDifference(vel, t, h), 1e-8 * p.maxAcceleration()) << "t = " << t;
    }
  }
}

TEST(TrapezoidalAccelerationProfile, DefaultPeaksAreThePapers) {
  const TrapezoidalAccelerationProfile p(kL, kT);  // ramp 1/3, no cruise
  // v_max = 2L/T, a_max = v_max / (T_a (1 - r)) with T_a = T/2, r = 1/3.
  const double v_max = 2.0 * kL / kT;
  const double a_max = v_max / (0.5 * kT * (2.0 / 3.0));
  EXPECT_NEAR(p.maxSpeed(), v_max, 1e-14);
  EXPECT_NEAR(p.maxAcceleration(), a_max, 1e-13);
  EXPECT_NEAR(p.maxJerk(), a_max / 0.15, 1e-12);
  EXPECT_NEAR(p.maxSpeed(), 1.978, 5e-4);  // the values quoted in the scenario defaults
  EXPECT_NEAR(p.maxAcceleration(), 6.59, 5e-3);
}

TEST(TrapezoidalAccelerationProfile, SampledPeaksEqualMaxSpeedAndAcceleration) {
  for (const Fractions& f : fractionCases()) {
    SCOPED_TRACE(label(f));
    const TrapezoidalAccelerationProfile p(kL, kT, f.ramp, f.cruise);
    // Closed forms of the header: L = v_max (T_a + c T), v_max = a_max T_a (1 - r).
    const double Ta = 0.5 * (1.0 - f.cruise) * kT;
    EXPECT_NEAR(p.maxSpeed() * (Ta + f.cruise * kT), kL, 1e-14);
    EXPECT_NEAR(p.maxAcceleration() * Ta * (1.0 - f.ramp), p.maxSpeed(), 1e-13);

    // A grid of step 1e-6 s: ṡ is flat (quadratic) at its peak, so the grid
    // finds it to J δ² / 2 ~ 1e-11; s̈ may peak at a single point (r = 0.5),
    // where the grid finds it to J δ, δ ≤ half a step.
    const int n = 900000;
    double v_peak = 0.0, a_peak = 0.0, a_trough = 0.0;
    for (int i = 0; i <= n; ++i) {
      const ProfileSample s = p.at(kT * i / n);
      v_peak = std::max(v_peak, s.sd_m_per_s);
      a_peak = std::max(a_peak, s.sdd_m_per_s2);
      a_trough = std::min(a_trough, s.sdd_m_per_s2);
    }
    EXPECT_LE(v_peak, p.maxSpeed() * (1.0 + 1e-14));
    EXPECT_NEAR(v_peak, p.maxSpeed(), 1e-9 * p.maxSpeed());
    EXPECT_LE(a_peak, p.maxAcceleration() * (1.0 + 1e-14));
    EXPECT_NEAR(a_peak, p.maxAcceleration(), 0.5e-6 * p.maxJerk() + 1e-13);
    EXPECT_NEAR(a_trough, -a_peak, 0.5e-6 * p.maxJerk() + 1e-13);
  }
}

#define EXPECT_THROW_MENTIONING(statement, needle)                                             \
  do {                                                                                         \
    try {                                                                                      \
      statement;                                                                               \
      ADD_FAILURE() << #statement " did not throw";                                            \
    } catch (const std::invalid_argument& e) {                                                 \
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what(); \
    }                                                                                          \
  } while (false)

TEST(TrapezoidalAccelerationProfile, RejectsInvalidParameters) {
  using P = TrapezoidalAccelerationProfile;
  const double nan = std::nan(""), inf = HUGE_VAL;
  for (double L : {0.0, -0.89, nan, inf}) EXPECT_THROW_MENTIONING(P(L, kT), "line_length_m must be finite and > 0");
  for (double T : {0.0, -0.9, nan, inf}) EXPECT_THROW_MENTIONING(P(kL, T), "motion_time_s must be finite and > 0");
  for (double r : {0.0, -0.1, 0.5000001, 1.0, nan})
    EXPECT_THROW_MENTIONING(P(kL, kT, r, 0.0), "ramp_fraction must be in (0, 0.5]");
  for (double c : {-1e-9, 1.0, 2.0, nan})
    EXPECT_THROW_MENTIONING(P(kL, kT, 1.0 / 3.0, c), "cruise_fraction must be in [0, 1)");
  // The edges of the allowed ranges are accepted.
  EXPECT_NO_THROW(P(kL, kT, 0.5, 0.0));
  EXPECT_NO_THROW(P(kL, kT, 1e-6, 0.999));
  // The offending value is printed.
  EXPECT_THROW_MENTIONING(P(kL, kT, 0.7, 0.0), "got 0.7");
}

TEST(LineTrajectory, RestsBeforeAndAfterTheMotion) {
  const Vec3 start(0.4, -0.3, 0.75), u(0.0, 1.0, 0.0);
  const TrapezoidalAccelerationProfile p(kL, kT);
  const LineTrajectory line(start, u, p, 0.1);
  EXPECT_DOUBLE_EQ(line.motionStart(), 0.1);
  EXPECT_DOUBLE_EQ(line.motionEnd(), 1.0);
  for (double t : {0.0, 0.05, 0.1}) {
    const CartesianReference r = line.at(t);
    EXPECT_EQ(r.p_m, start) << "t = " << t;
    EXPECT_EQ(r.pd_m_per_s, Vec3::Zero());
    EXPECT_EQ(r.pdd_m_per_s2, Vec3::Zero());
  }
  for (double t : {1.0, 1.05, 1.1, 5.0}) {
    const CartesianReference r = line.at(t);
    EXPECT_LE((r.p_m - (start + kL * u)).norm(), 1e-15) << "t = " << t;
    EXPECT_EQ(r.pd_m_per_s, Vec3::Zero());
    EXPECT_EQ(r.pdd_m_per_s2, Vec3::Zero());
  }
  EXPECT_LE((line.end() - Vec3(0.4, 0.59, 0.75)).norm(), 1e-15);
}

TEST(LineTrajectory, FollowsTheProfileAlongTheDirection) {
  const Vec3 start(0.45, -0.445, 0.75);
  const Vec3 raw(3.0, 0.0, 4.0);  // not unit: normalised to (0.6, 0, 0.8)
  const Vec3 u(0.6, 0.0, 0.8);
  const double rest = 0.1;
  const TrapezoidalAccelerationProfile p(kL, kT, 0.25, 0.2);
  const LineTrajectory line(start, raw, p, rest);
  EXPECT_LE((line.direction() - u).norm(), 1e-15);
  EXPECT_NEAR(line.direction().norm(), 1.0, 1e-15);
  for (int i = 0; i <= 100; ++i) {
    const double t = 1.2 * i / 100;
    const ProfileSample s = p.at(t - rest);
    const CartesianReference r = line.at(t);
    const Vec3 dp = r.p_m - start;
    // On the line, at arc length s; velocity and acceleration along it.
    EXPECT_LE(dp.cross(u).norm(), 1e-15) << "t = " << t;
    EXPECT_NEAR(dp.dot(u), s.s_m, 1e-15) << "t = " << t;
    EXPECT_LE((r.pd_m_per_s - s.sd_m_per_s * u).norm(), 1e-14) << "t = " << t;
    EXPECT_LE(r.pd_m_per_s.cross(u).norm(), 1e-14) << "t = " << t;
    EXPECT_LE((r.pdd_m_per_s2 - s.sdd_m_per_s2 * u).norm(), 1e-13) << "t = " << t;
    // Orientation is constant: the φ part of the task reference is zero.
    EXPECT_EQ(r.taskPose().tail<3>(), Vec3::Zero());
    EXPECT_EQ(r.taskPose().head<3>(), r.p_m);
    EXPECT_EQ(r.taskVelocity().head<3>(), r.pd_m_per_s);
    EXPECT_EQ(r.taskAcceleration().head<3>(), r.pdd_m_per_s2);
  }
  EXPECT_LE((line.at(10.0).p_m - (start + kL * u)).norm(), 1e-15);
}

TEST(LineTrajectory, RejectsInvalidArguments) {
  const TrapezoidalAccelerationProfile p(kL, kT);
  const double nan = std::nan("");
  EXPECT_THROW_MENTIONING(LineTrajectory(Vec3::Zero(), Vec3::Zero(), p, 0.1), "line_direction");
  EXPECT_THROW_MENTIONING(LineTrajectory(Vec3::Zero(), Vec3(nan, 1.0, 0.0), p, 0.1), "line_direction");
  EXPECT_THROW_MENTIONING(LineTrajectory(Vec3::Zero(), Vec3(0.0, 1.0, 0.0), p, -0.1), "rest_before_s");
  EXPECT_THROW_MENTIONING(LineTrajectory(Vec3::Zero(), Vec3(0.0, 1.0, 0.0), p, nan), "rest_before_s");
  EXPECT_THROW_MENTIONING(LineTrajectory(Vec3(nan, 0.0, 0.0), Vec3(0.0, 1.0, 0.0), p, 0.1), "start_m");
  EXPECT_NO_THROW(LineTrajectory(Vec3::Zero(), Vec3(0.0, 1e-3, 0.0), p, 0.0));
}

TEST(LineTrajectory, FromScenarioDefaults) {
  const Scenario sc;
  const Vec3 start(0.5, -0.4, 0.8);
  const LineTrajectory line = makeLineTrajectory(sc.trajectory, start);
  EXPECT_EQ(line.profile().length(), sc.trajectory.length);
  EXPECT_EQ(line.profile().duration(), sc.trajectory.duration);
  EXPECT_EQ(line.profile().rampFraction(), sc.trajectory.ramp_fraction);
  EXPECT_EQ(line.profile().cruiseFraction(), sc.trajectory.cruise_fraction);
  EXPECT_DOUBLE_EQ(line.motionStart(), sc.trajectory.rest_before);
  EXPECT_NEAR(line.motionEnd() + sc.trajectory.rest_after, sc.totalDuration(), 1e-15);
  EXPECT_LE((line.at(sc.totalDuration()).p_m - (start + sc.trajectory.length * sc.trajectory.direction)).norm(), 1e-15);
}

}  // namespace
}  // namespace lwr
