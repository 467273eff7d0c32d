// Waypoint paths and joint moves (experiments/sim/waypoint_path.h), checked
// against their definitions: the waypoints at their times, C² at every join
// and knot (one-sided limits agree), finite differences of position giving
// the velocity and of velocity the acceleration, the slerp against Eigen's
// own slerp and its angular velocity against finite differences of the
// orientation, the quintic's end states and peak speed.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "experiments/sim/waypoint_path.h"

namespace lwr {
namespace {

Eigen::Quaterniond rot(double angle, const Vec3& axis) { return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())); }

// A start and four waypoints with orientation changes about different axes.
std::vector<PathPoint> somePoints() {
  const Eigen::Quaterniond q0 = rot(0.3, Vec3(1, 2, 3));
  return {{0.0, Vec3(0.5, -0.2, 0.5), q0},
          {0.6, Vec3(0.55, 0.0, 0.45), rot(0.4, Vec3(0, 0, 1)) * q0},
          {1.1, Vec3(0.5, 0.15, 0.5), rot(-0.3, Vec3(1, 0, 0)) * q0},
          {1.9, Vec3(0.45, 0.1, 0.6), rot(0.5, Vec3(0, 1, 1)) * q0},
          {2.5, Vec3(0.4, -0.1, 0.55), q0}};
}

// Log map of q_b q_aᵀ (world frame rotation vector).
Vec3 rotationVector(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  Eigen::Quaterniond d = b * a.conjugate();
  if (d.w() < 0) d.coeffs() = -d.coeffs();
  const Eigen::AngleAxisd aa(d);
  return aa.angle() * aa.axis();
}

TEST(Quintic, EndStatesAndDerivatives) {
  const QuinticSample a = restToRestQuintic(0.0), b = restToRestQuintic(1.0);
  EXPECT_EQ(a.s, 0.0);
  EXPECT_EQ(b.s, 1.0);
  EXPECT_EQ(a.sd, 0.0);
  EXPECT_EQ(b.sdd, 0.0);
  // The polynomial's own limits at the ends (not the clamped branches).
  EXPECT_NEAR(restToRestQuintic(1e-9).sdd, 0.0, 1e-6);
  EXPECT_NEAR(restToRestQuintic(1.0 - 1e-9).sdd, 0.0, 1e-6);
  EXPECT_NEAR(restToRestQuintic(1.0 - 1e-9).s, 1.0, 1e-12);
  const double h = 1e-5;
  for (double tau = 0.05; tau < 1.0; tau += 0.1) {
    EXPECT_NEAR((restToRestQuintic(tau + h).s - restToRestQuintic(tau - h).s) / (2 * h), restToRestQuintic(tau).sd, 1e-8);
    EXPECT_NEAR((restToRestQuintic(tau + h).sd - restToRestQuintic(tau - h).sd) / (2 * h), restToRestQuintic(tau).sdd,
                1e-7);
  }
  EXPECT_DOUBLE_EQ(restToRestQuintic(0.5).sd, 15.0 / 8.0);  // the peak speed of a unit move in unit time
}

class PathTimings : public ::testing::TestWithParam<PathTiming> {};

TEST_P(PathTimings, HitsEveryWaypointAtItsTime) {
  const std::vector<PathPoint> w = somePoints();
  const WaypointPath path(w, GetParam());
  for (const PathPoint& p : w) {
    const PoseSample s = path.at(p.t_s);
    EXPECT_LT((s.p_m - p.p_m).norm(), 1e-12) << "t = " << p.t_s;
    EXPECT_LT(s.q.angularDistance(p.q), 1e-12) << "t = " << p.t_s;
    EXPECT_LT(s.w_rad_per_s.norm(), 1e-9) << "the rotation rests at every waypoint";
  }
  // At rest before and after, exactly at the end points.
  EXPECT_EQ(path.at(-1.0).p_m, w.front().p_m);
  EXPECT_EQ(path.at(9.0).p_m, w.back().p_m);
  EXPECT_EQ(path.at(9.0).pd_m_per_s, Vec3::Zero());
}

// One-sided limits at every join (and every spline knot, and the two ends
// against the rest): position, velocity and acceleration agree from both
// sides to O(δ), while a jump would be O(1) (the path's accelerations are
// about 1 m/s², its angular ones about 1 rad/s²).
TEST_P(PathTimings, IsC2AtEveryJoinAndKnot) {
  const WaypointPath path(somePoints(), GetParam());
  std::vector<double> joins = path.splineKnots();
  for (const PathPoint& p : path.points()) joins.push_back(p.t_s);
  const double d = 1e-7;
  double max_acc = 0.0;
  for (const double t : joins) {
    const PoseSample a = path.at(t - d), b = path.at(t + d);
    EXPECT_LT((a.p_m - b.p_m).norm(), 1e-6) << "t = " << t;
    EXPECT_LT((a.pd_m_per_s - b.pd_m_per_s).norm(), 1e-5) << "t = " << t;
    EXPECT_LT((a.pdd_m_per_s2 - b.pdd_m_per_s2).norm(), 1e-4) << "t = " << t;
    EXPECT_LT((a.w_rad_per_s - b.w_rad_per_s).norm(), 1e-5) << "t = " << t;
    EXPECT_LT((a.wd_rad_per_s2 - b.wd_rad_per_s2).norm(), 1e-4) << "t = " << t;
    max_acc = std::max(max_acc, path.at(t + 0.05).pdd_m_per_s2.norm());
  }
  EXPECT_GT(max_acc, 0.1);  // the bounds above are small against what moves
}

TEST_P(PathTimings, FiniteDifferencesGiveVelocityAndAcceleration) {
  const WaypointPath path(somePoints(), GetParam());
  const double h = 1e-5;
  for (double t = 0.013; t < path.duration(); t += 0.07) {
    const PoseSample s = path.at(t), a = path.at(t - h), b = path.at(t + h);
    EXPECT_LT(((b.p_m - a.p_m) / (2 * h) - s.pd_m_per_s).norm(), 1e-7) << "t = " << t;
    EXPECT_LT(((b.pd_m_per_s - a.pd_m_per_s) / (2 * h) - s.pdd_m_per_s2).norm(), 1e-6) << "t = " << t;
    EXPECT_NEAR(s.q.norm(), 1.0, 1e-14) << "t = " << t;
    EXPECT_LT((rotationVector(a.q, b.q) / (2 * h) - s.w_rad_per_s).norm(), 1e-7) << "t = " << t;
    EXPECT_LT(((b.w_rad_per_s - a.w_rad_per_s) / (2 * h) - s.wd_rad_per_s2).norm(), 1e-6) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Timing, PathTimings, ::testing::Values(PathTiming::Segment, PathTiming::Path));

TEST(WaypointPath, OrientationIsEigensSlerpWithTheQuintic) {
  const std::vector<PathPoint> w = somePoints();
  const WaypointPath path(w, PathTiming::Path);
  for (std::size_t i = 1; i < w.size(); ++i)
    for (double f = 0.1; f < 1.0; f += 0.2) {
      const double t = w[i - 1].t_s + f * (w[i].t_s - w[i - 1].t_s);
      const Eigen::Quaterniond ref = w[i - 1].q.slerp(restToRestQuintic(f).s, w[i].q);
      EXPECT_LT(path.at(t).q.angularDistance(ref), 1e-12) << "segment " << i << ", fraction " << f;
    }
}

TEST(WaypointPath, SegmentTimingMovesStraightAndStops) {
  const std::vector<PathPoint> w = somePoints();
  const WaypointPath path(w, PathTiming::Segment);
  const PoseSample s = path.at(0.5 * (w[1].t_s + w[2].t_s));
  EXPECT_LT((s.p_m - 0.5 * (w[1].p_m + w[2].p_m)).norm(), 1e-12);  // σ(1/2) = 1/2 on the chord
  EXPECT_LT(path.at(w[2].t_s).pd_m_per_s.norm(), 1e-12);
}

TEST(WaypointPath, PathTimingDoesNotStopAtInnerWaypoints) {
  const std::vector<PathPoint> w = somePoints();
  const WaypointPath path(w, PathTiming::Path);
  EXPECT_GT(path.at(w[2].t_s).pd_m_per_s.norm(), 0.05);
  // One waypoint: the spline of three pieces is still at rest at both ends.
  const WaypointPath one({w[0], w[1]}, PathTiming::Path);
  EXPECT_LT((one.at(w[1].t_s).p_m - w[1].p_m).norm(), 1e-12);
  EXPECT_LT(one.at(1e-9).pdd_m_per_s2.norm(), 1e-6);
  EXPECT_LT(one.at(w[1].t_s - 1e-9).pdd_m_per_s2.norm(), 1e-6);
}

TEST(WaypointPath, RejectsBadPoints) {
  std::vector<PathPoint> w = somePoints();
  EXPECT_THROW(WaypointPath({w[0]}, PathTiming::Segment), std::invalid_argument);
  w[2].t_s = w[1].t_s;
  EXPECT_THROW(WaypointPath(w, PathTiming::Segment), std::invalid_argument);
  w = somePoints();
  w[0].t_s = 0.1;
  EXPECT_THROW(WaypointPath(w, PathTiming::Path), std::invalid_argument);
  w = somePoints();
  w[3].p_m.x() = std::nan("");
  EXPECT_THROW(WaypointPath(w, PathTiming::Path), std::invalid_argument);
}

TEST(JointMove, EndsAtRestAndFollowsTheQuintic) {
  Vec7 q0, qf;
  q0 << 0.1, -0.5, 0.2, 1.0, -0.3, 0.4, 0.0;
  qf << -0.4, 0.3, 0.2, 1.5, 0.5, -0.6, 1.2;
  const double T = 1.7;
  const JointMove m(q0, qf, T);
  EXPECT_EQ(m.at(0.0).q, q0);
  EXPECT_EQ(m.at(T).q, q0 + (qf - q0));
  EXPECT_LT((m.at(T).q - qf).norm(), 1e-15);
  for (const double t : {1e-9, T - 1e-9}) {
    EXPECT_LT(m.at(t).qd.norm(), 1e-6);
    EXPECT_LT(m.at(t).qdd.norm(), 1e-6);
  }
  const double h = 1e-5;
  double peak = 0.0;
  for (double t = 0.01; t < T; t += 0.01) {
    EXPECT_LT(((m.at(t + h).q - m.at(t - h).q) / (2 * h) - m.at(t).qd).norm(), 1e-8);
    EXPECT_LT(((m.at(t + h).qd - m.at(t - h).qd) / (2 * h) - m.at(t).qdd).norm(), 1e-7);
    peak = std::max(peak, m.at(t).qd.cwiseAbs().maxCoeff());
  }
  EXPECT_NEAR(m.peakSpeed().maxCoeff(), peak, 1e-3);
  EXPECT_DOUBLE_EQ(m.at(0.5 * T).qd.cwiseAbs().maxCoeff(), m.peakSpeed().maxCoeff());
  EXPECT_THROW(JointMove(q0, qf, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace lwr
