#pragma once
// Reference paths other than the paper's line (docs/options.md, "Paths";
// docs/design.md sec. 13): a Cartesian path through timed waypoints, and a
// joint-space rest-to-rest move. Eigen only; the conversion to the task
// coordinates of the controller (φ relative to R_0) is in
// experiments/sim/reference_path.h.
//
// Rest-to-rest quintic: σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1], with
// σ'(0) = σ'(1) = 0 and σ''(0) = σ''(1) = 0, so a motion that is at rest
// before and after it is C² (position, velocity and acceleration continuous;
// only the jerk jumps, as in the line's profile, experiments/sim/trajectory.h).
#include <vector>

#include <Eigen/Geometry>

#include "model/types.h"

namespace lwr {

struct QuinticSample {
  double s = 0.0, sd = 0.0, sdd = 0.0;  // σ and its derivatives with respect to τ
};
// σ(τ), clamped: 0 for τ <= 0, 1 for τ >= 1.
QuinticSample restToRestQuintic(double tau);

enum class PathTiming { Segment, Path };

// A waypoint of the path: time from the start of the motion, position and
// orientation (world frame).
struct PathPoint {
  double t_s = 0.0;
  Vec3 p_m = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

// Pose, twist and acceleration of the reference (world frame): ω the
// angular velocity, ω̇ its derivative.
struct PoseSample {
  Vec3 p_m = Vec3::Zero(), pd_m_per_s = Vec3::Zero(), pdd_m_per_s2 = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 w_rad_per_s = Vec3::Zero(), wd_rad_per_s2 = Vec3::Zero();
};

// The flange from points[0] (t = 0, the start of the path) through
// points[1..N] at their times, at rest before 0 and after t_N.
//  - Orientation, both timings: slerp from waypoint i−1 to i with the quintic
//    σ over [t_{i−1}, t_i]: R(t) = exp(σ θ_i [a_i]×) R_{i−1}, a_i, θ_i the
//    world axis and angle (≤ π, the shorter way) of R_i R_{i−1}ᵀ, so
//    ω = σ̇ θ_i a_i and ω̇ = σ̈ θ_i a_i (a constant axis per segment). The
//    rotation comes to rest at every waypoint (ω = ω̇ = 0 there), which is
//    what keeps it C² across joins of segments with different axes.
//  - Position, Segment: a straight segment per pair with the same σ: at rest
//    at every waypoint, each reached at its time.
//  - Position, Path: one cubic spline in time through all the waypoints at
//    their times, C² at every knot, with ṗ = p̈ = 0 at both ends. A cubic
//    spline through N+1 points has N+3 free constants per coordinate, two
//    short of the four end conditions, so two free knots are added, at the
//    middle of the first and of the last interval (thirds when N = 1), where
//    the spline is not made to pass anywhere (Biagiotti & Melchiorri,
//    "Trajectory Planning for Automatic Machines and Robots", 2008, sec.
//    4.4.4). The flange passes through the waypoints without stopping.
// Throws std::invalid_argument unless there are ≥ 2 points, the times start
// at 0 and strictly increase, and everything is finite.
class WaypointPath {
 public:
  WaypointPath(std::vector<PathPoint> points, PathTiming timing);

  PoseSample at(double t_from_motion_start_s) const;
  double duration() const { return points_.back().t_s; }
  const std::vector<PathPoint>& points() const { return points_; }
  // The knots of the position spline (Path timing; empty for Segment).
  const std::vector<double>& splineKnots() const { return knots_; }

 private:
  void fitSpline();
  int segmentAt(double t) const;  // the i of [t_{i−1}, t_i] holding t, 1..N

  std::vector<PathPoint> points_;
  PathTiming timing_;
  std::vector<Vec3> axis_;    // a_i per segment (index i − 1)
  std::vector<double> angle_; // θ_i
  std::vector<double> knots_;
  std::vector<Eigen::Matrix<double, 4, 3>> coeff_;  // per spline piece: p = c0 + c1 u + c2 u² + c3 u³
};

// q(t) = q0 + σ((t) / T) (q_f − q0) for t in [0, T], at rest outside.
struct JointSample {
  Vec7 q = Vec7::Zero(), qd = Vec7::Zero(), qdd = Vec7::Zero();
};
class JointMove {
 public:
  JointMove(const Vec7& q0, const Vec7& q_final, double duration_s);  // throws on T <= 0 or non-finite input
  JointSample at(double t_from_motion_start_s) const;
  // max |q̇_j| = (15/8) |Δq_j| / T, the quintic's peak speed at τ = 1/2.
  Vec7 peakSpeed() const;
  double duration() const { return T_; }

 private:
  Vec7 q0_, dq_;
  double T_;
};

}  // namespace lwr
