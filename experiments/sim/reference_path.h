#pragma once
// The reference of a run for each trajectory.type (docs/options.md, "Paths";
// docs/design.md sec. 13), in the controller's task coordinates (p, φ),
// φ = ZYX angles of R_d R_0ᵀ, R_0 the flange orientation at q_initial
// (model/task_pose.h):
//   φ_d = ZYX(R_d R_0ᵀ),  φ̇_d = T(φ_d)⁻¹ ω_d,  φ̈_d = T(φ_d)⁻¹ (ω̇_d − Ṫ(φ_d, φ̇_d) φ̇_d),
// from ω = T(φ) φ̇ (Siciliano et al. 2009, eq. (3.64)) and its derivative.
// T is singular at φ2 = ±π/2, so the start checks keep |φ2| of every
// reference orientation within kMaxTaskPitch_rad (docs/design.md sec. 12).
#include <memory>
#include <vector>

#include "experiments/scenario/scenario.h"
#include "experiments/sim/trajectory.h"
#include "experiments/sim/waypoint_path.h"
#include "model/rigid_body_model.h"

namespace lwr {

inline constexpr double kMaxTaskPitch_rad = 1.2217304763960306;  // 70°, 20° from the Euler singularity

// The task coordinates of a world-frame orientation R, angular velocity ω and
// its derivative ω̇, relative to R_0, into out's φ part.
void setTaskOrientation(const Mat3& R, const Vec3& w, const Vec3& wd, const Mat3& R0, CartesianReference& out);

// The points of a waypoints path: the start (p_start, R_0 at t = 0) and the
// enabled waypoints (waypoint.frame world or start, waypoint.orientation).
std::vector<PathPoint> scenarioWaypoints(const Scenario& sc, const Vec3& p_start, const Mat3& R0);
PathTiming scenarioTiming(const TrajectoryConfig& t);

// A waypoints path after trajectory.rest_before.
class WaypointReference : public Reference {
 public:
  WaypointReference(WaypointPath path, const Mat3& R0, double rest_before_s);
  CartesianReference at(double t_run_s) const override;
  const WaypointPath& path() const { return path_; }

 private:
  WaypointPath path_;
  Mat3 R0_;
  double rest_before_s_;
};

// A joint-space quintic from q_initial to q_final, seen by the Cartesian
// controller as the pose of the flange along it (the model's kinematics):
// x_d = (p, φ)(q_d), ẋ_d from J q̇_d, ẍ_d from J q̈_d + J̇ q̇_d. The
// controller tracks the flange, not the joints: its null space (eq. 22)
// may leave the elbow elsewhere than q_d(t).
class JointReference : public Reference {
 public:
  JointReference(const Model& model, JointMove move, const Mat3& R0, double rest_before_s);
  CartesianReference at(double t_run_s) const override;
  const JointMove& move() const { return move_; }

 private:
  Model model_;
  JointMove move_;
  Mat3 R0_;
  double rest_before_s_;
  mutable Data d_;  // workspace: one reference per run
};

// The reference of sc.trajectory.type: start_m is where the path starts (the
// flange at q_initial plus start_offset), R0 the flange orientation there.
std::unique_ptr<Reference> makeReference(const Scenario& sc, const Model& model, const Vec3& start_m, const Mat3& R0);

}  // namespace lwr
