#pragma once
// The reference trajectory of De Luca & Ferrajoli 2008, sec. VI: the flange
// moves along a horizontal straight line (L = 0.89 m in T = 0.9 s) with
// constant orientation, at rest for a while before and after the motion. The
// arc length s(t) follows a trapezoidal ACCELERATION profile, so s is C²:
// position, velocity and acceleration are continuous (only the jerk jumps).
// The Cartesian inverse-dynamics controller, eqs. (20)-(22), feeds s̈ forward,
// so a jump in s̈ (a trapezoidal velocity profile) would inject a torque step
// that the momentum residual, eq. (7), could mistake for a collision.
//
// Profile (ramp fraction r, cruise fraction c, T_a = (1 - c) T / 2, τ = r T_a,
// J = a_max / τ), times from the start of the motion:
//   [0, τ]               s̈ ramps 0 → a_max       jerk +J
//   [τ, T_a - τ]         s̈ = a_max               (empty when r = 0.5)
//   [T_a - τ, T_a]       s̈ ramps a_max → 0       jerk -J
//   [T_a, T_a + c T]     s̈ = 0, ṡ = v_max        cruise (empty when c = 0)
//   [T_a + c T, T]       the negative mirror of [0, T_a]
// By the symmetry of each phase about its midpoint,
//   v_max = a_max T_a (1 - r),     L = v_max (T_a + c T),
// so v_max = L / (T_a + c T) and a_max = v_max / (T_a (1 - r)). Defaults
// (r = 1/3, c = 0): v_max = 2L/T ≈ 1.978 m/s, a_max ≈ 6.59 m/s².
#include <vector>

#include "experiments/sim/trajectory_config.h"
#include "model/types.h"

namespace lwr {

// Arc length along the line and its first two time derivatives.
struct ProfileSample {
  double s_m = 0.0;
  double sd_m_per_s = 0.0;
  double sdd_m_per_s2 = 0.0;
};

// Scalar s(t) from 0 to L on t ∈ [0, T], evaluated exactly: a cubic on each
// jerk segment, a quadratic where s̈ is constant, linear in the cruise. The
// state at every segment start is a closed-form expression of (L, T, r, c),
// not the result of integrating earlier segments, so rounding does not
// accumulate along the profile.
class TrapezoidalAccelerationProfile {
 public:
  // Throws std::invalid_argument, naming the parameter and its allowed range, unless L and T are finite and > 0,
  // ramp_fraction ∈ (0, 0.5] and cruise_fraction ∈ [0, 1).
  TrapezoidalAccelerationProfile(double line_length_m, double motion_time_s, double ramp_fraction = 1.0 / 3.0,
                                 double cruise_fraction = 0.0);

  // t < 0: at rest at s = 0; t ≥ T: at rest at s = L.
  ProfileSample at(double t_from_motion_start_s) const;

  double length() const { return length_m_; }
  double duration() const { return motion_time_s_; }
  double rampFraction() const { return ramp_fraction_; }
  double cruiseFraction() const { return cruise_fraction_; }
  double maxSpeed() const { return v_max_m_per_s_; }
  double maxAcceleration() const { return a_max_m_per_s2_; }
  double maxJerk() const { return j_max_m_per_s3_; }  // a_max / τ

  // Times from motion start, ascending, where the jerk changes value,
  // including 0 and T (where the profile leaves and rejoins rest). Without a
  // cruise the ramp down of the acceleration phase and the ramp down of the
  // deceleration phase have the same jerk, so T/2 is not a boundary; with a
  // triangular acceleration (r = 0.5) the constant-s̈ segments vanish.
  std::vector<double> segmentBoundaries() const;

 private:
  // One polynomial piece: from t0 on, s = s0 + v0 u + a0 u²/2 + j u³/6, u = t - t0.
  struct Segment {
    double t0_s, s0_m, v0_m_per_s, a0_m_per_s2, jerk_m_per_s3;
  };

  double length_m_, motion_time_s_, ramp_fraction_, cruise_fraction_;
  double v_max_m_per_s_, a_max_m_per_s2_, j_max_m_per_s3_;
  std::vector<Segment> segments_;  // non-empty pieces, by t0
};

// Desired flange pose and its derivatives in the task coordinates of
// model/task_pose.h: position p and φ = ZYX angles of R_d R_0ᵀ (R_0 the
// flange orientation at the start). The paper's line keeps R_d = R_0, so its
// φ, φ̇, φ̈ are exactly zero; other paths (experiments/sim/reference_path.h)
// set them.
struct CartesianReference {
  Vec3 p_m = Vec3::Zero();
  Vec3 pd_m_per_s = Vec3::Zero();
  Vec3 pdd_m_per_s2 = Vec3::Zero();
  Vec3 phi_rad = Vec3::Zero();
  Vec3 phid_rad_per_s = Vec3::Zero();
  Vec3 phidd_rad_per_s2 = Vec3::Zero();

  // x_d, ẋ_d, ẍ_d of the six task coordinates (p, φ).
  Vec6 taskPose() const { return (Vec6() << p_m, phi_rad).finished(); }
  Vec6 taskVelocity() const { return (Vec6() << pd_m_per_s, phid_rad_per_s).finished(); }
  Vec6 taskAcceleration() const { return (Vec6() << pdd_m_per_s2, phidd_rad_per_s2).finished(); }
};

// The reference of a run: the line below, or a path of
// experiments/sim/reference_path.h (trajectory.type).
class Reference {
 public:
  virtual ~Reference() = default;
  // t measured from the start of the run.
  virtual CartesianReference at(double t_run_s) const = 0;
};

// x_d(t) for a whole run: at rest at start_m for rest_before_s, then the line
// start_m + s(t) u, then at rest at start_m + L u for as long as the run lasts
// (the rest after the motion needs no parameter here).
class LineTrajectory : public Reference {
 public:
  // direction is normalised here; zero or non-finite → std::invalid_argument,
  // as are a non-finite start_m and a negative or non-finite rest_before_s.
  LineTrajectory(const Vec3& start_m, const Vec3& direction, const TrapezoidalAccelerationProfile& profile,
                 double rest_before_s);

  // t measured from the start of the run.
  CartesianReference at(double t_run_s) const override;

  const Vec3& start() const { return start_m_; }
  const Vec3& direction() const { return direction_; }  // unit vector
  Vec3 end() const { return start_m_ + profile_.length() * direction_; }
  const TrapezoidalAccelerationProfile& profile() const { return profile_; }
  double motionStart() const { return rest_before_s_; }
  double motionEnd() const { return rest_before_s_ + profile_.duration(); }

 private:
  Vec3 start_m_;
  Vec3 direction_;
  TrapezoidalAccelerationProfile profile_;
  double rest_before_s_;
};

// The profile and line of the trajectory section (length, duration,
// ramp_fraction, cruise_fraction, direction, rest_before). start_m is the
// line's start (the flange position at q_initial plus start_offset), which
// needs the model's forward kinematics and so is the caller's to compute.
TrapezoidalAccelerationProfile makeProfile(const TrajectoryConfig& trajectory);
LineTrajectory makeLineTrajectory(const TrajectoryConfig& trajectory, const Vec3& start_m);

}  // namespace lwr
