// Waypoint paths and joint moves (see waypoint_path.h for the construction
// and why it is C²).
#include "experiments/sim/waypoint_path.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lwr {

QuinticSample restToRestQuintic(double tau) {
  if (tau <= 0.0) return {0.0, 0.0, 0.0};
  if (tau >= 1.0) return {1.0, 0.0, 0.0};
  const double u = 1.0 - tau;
  return {tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau), 30.0 * tau * tau * u * u,
          60.0 * tau * u * (1.0 - 2.0 * tau)};
}

WaypointPath::WaypointPath(std::vector<PathPoint> points, PathTiming timing)
    : points_(std::move(points)), timing_(timing) {
  if (points_.size() < 2) throw std::invalid_argument("WaypointPath: needs the start and at least one waypoint");
  if (points_.front().t_s != 0.0) throw std::invalid_argument("WaypointPath: the start must be at t = 0");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    PathPoint& w = points_[i];
    if (!std::isfinite(w.t_s) || !w.p_m.allFinite() || !w.q.coeffs().allFinite() || !(w.q.norm() > 0.0))
      throw std::invalid_argument("WaypointPath: waypoint " + std::to_string(i) + " is not finite");
    if (i > 0 && !(w.t_s > points_[i - 1].t_s))
      throw std::invalid_argument("WaypointPath: the time of waypoint " + std::to_string(i) +
                                  " is not after the previous one");
    w.q.normalize();
    if (i == 0) continue;
    Eigen::Quaterniond d = w.q * points_[i - 1].q.conjugate();
    if (d.w() < 0.0) d.coeffs() = -d.coeffs();  // the shorter way round
    const Eigen::AngleAxisd aa(d);
    const bool still = aa.angle() == 0.0;
    axis_.push_back(still ? Vec3::UnitX() : aa.axis());
    angle_.push_back(still ? 0.0 : aa.angle());
  }
  if (timing_ == PathTiming::Path) fitSpline();
}

// The coefficients of K cubic pieces, 4K unknowns per coordinate: rest at
// both ends (6 equations), value, slope and curvature continuous at the K−1
// inner knots (3(K−1)), through the N−1 inner waypoints (N−1); with K = N + 2
// that is 4K (waypoint_path.h).
void WaypointPath::fitSpline() {
  const int N = static_cast<int>(points_.size()) - 1;
  const double t0 = points_[0].t_s, t1 = points_[1].t_s, tN = points_[N].t_s, tM = points_[N - 1].t_s;
  std::vector<int> real_knot(points_.size(), -1);  // waypoint -> knot index
  knots_.push_back(t0);
  if (N == 1) {
    knots_ = {t0, t0 + (t1 - t0) / 3.0, t0 + 2.0 * (t1 - t0) / 3.0, t1};
  } else {
    knots_.push_back(0.5 * (t0 + t1));
    for (int i = 1; i < N; ++i) {
      real_knot[static_cast<std::size_t>(i)] = static_cast<int>(knots_.size());
      knots_.push_back(points_[static_cast<std::size_t>(i)].t_s);
    }
    knots_.push_back(0.5 * (tM + tN));
    knots_.push_back(tN);
  }
  const int K = static_cast<int>(knots_.size()) - 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4 * K, 4 * K);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4 * K, 3);
  int row = 0;
  // Value, slope, curvature of piece k at u: rows of c0..c3.
  auto basis = [](double u, int order) {
    Eigen::RowVector4d b;
    if (order == 0) b << 1.0, u, u * u, u * u * u;
    if (order == 1) b << 0.0, 1.0, 2.0 * u, 3.0 * u * u;
    if (order == 2) b << 0.0, 0.0, 2.0, 6.0 * u;
    return b;
  };
  for (int order = 0; order < 3; ++order) {  // at rest at P_0 and at P_N
    A.block<1, 4>(row, 0) = basis(0.0, order);
    if (order == 0) B.row(row) = points_.front().p_m.transpose();
    ++row;
    A.block<1, 4>(row, 4 * (K - 1)) = basis(knots_[K] - knots_[K - 1], order);
    if (order == 0) B.row(row) = points_.back().p_m.transpose();
    ++row;
  }
  for (int k = 1; k < K; ++k)
    for (int order = 0; order < 3; ++order, ++row) {
      A.block<1, 4>(row, 4 * (k - 1)) = basis(knots_[k] - knots_[k - 1], order);
      A.block<1, 4>(row, 4 * k) = -basis(0.0, order);
    }
  for (int i = 1; i < N; ++i, ++row) {
    A(row, 4 * real_knot[static_cast<std::size_t>(i)]) = 1.0;
    B.row(row) = points_[static_cast<std::size_t>(i)].p_m.transpose();
  }
  const Eigen::MatrixXd c = A.fullPivLu().solve(B);
  for (int k = 0; k < K; ++k) coeff_.push_back(c.block<4, 3>(4 * k, 0));
}

int WaypointPath::segmentAt(double t) const {
  int i = 1;
  while (i + 1 < static_cast<int>(points_.size()) && t > points_[static_cast<std::size_t>(i)].t_s) ++i;
  return i;
}

PoseSample WaypointPath::at(double t) const {
  PoseSample out;
  if (!(t > 0.0)) {  // at rest at the start (NaN included: the start, as before the motion)
    out.p_m = points_.front().p_m;
    out.q = points_.front().q;
    return out;
  }
  if (t >= duration()) {  // exactly the last waypoint, at rest
    out.p_m = points_.back().p_m;
    out.q = points_.back().q;
    return out;
  }
  const int i = segmentAt(t);
  const PathPoint &a = points_[static_cast<std::size_t>(i - 1)], &b = points_[static_cast<std::size_t>(i)];
  const double h = b.t_s - a.t_s;
  const QuinticSample s = restToRestQuintic((t - a.t_s) / h);
  const Vec3& axis = axis_[static_cast<std::size_t>(i - 1)];
  const double angle = angle_[static_cast<std::size_t>(i - 1)];
  out.q = (Eigen::Quaterniond(Eigen::AngleAxisd(s.s * angle, axis)) * a.q).normalized();
  out.w_rad_per_s = (s.sd / h * angle) * axis;
  out.wd_rad_per_s2 = (s.sdd / (h * h) * angle) * axis;
  if (timing_ == PathTiming::Segment) {
    const Vec3 d = b.p_m - a.p_m;
    out.p_m = a.p_m + s.s * d;
    out.pd_m_per_s = (s.sd / h) * d;
    out.pdd_m_per_s2 = (s.sdd / (h * h)) * d;
    return out;
  }
  std::size_t k = 0;
  while (k + 2 < knots_.size() && t >= knots_[k + 1]) ++k;
  const Eigen::Matrix<double, 4, 3>& c = coeff_[k];
  const double u = t - knots_[k];
  out.p_m = (c.row(0) + u * (c.row(1) + u * (c.row(2) + u * c.row(3)))).transpose();
  out.pd_m_per_s = (c.row(1) + u * (2.0 * c.row(2) + 3.0 * u * c.row(3))).transpose();
  out.pdd_m_per_s2 = (2.0 * c.row(2) + 6.0 * u * c.row(3)).transpose();
  return out;
}

JointMove::JointMove(const Vec7& q0, const Vec7& q_final, double duration_s)
    : q0_(q0), dq_(q_final - q0), T_(duration_s) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw std::invalid_argument("JointMove: duration_s must be finite and > 0");
  if (!q0.allFinite() || !q_final.allFinite()) throw std::invalid_argument("JointMove: q0 and q_final must be finite");
}

JointSample JointMove::at(double t) const {
  JointSample out;
  if (!(t > 0.0)) {
    out.q = q0_;
    return out;
  }
  if (t >= T_) {
    out.q = q0_ + dq_;
    return out;
  }
  const QuinticSample s = restToRestQuintic(t / T_);
  out.q = q0_ + s.s * dq_;
  out.qd = (s.sd / T_) * dq_;
  out.qdd = (s.sdd / (T_ * T_)) * dq_;
  return out;
}

Vec7 JointMove::peakSpeed() const { return (15.0 / 8.0 / T_) * dq_.cwiseAbs(); }

}  // namespace lwr
