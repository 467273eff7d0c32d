// The references of trajectory.type waypoints and joint (see reference_path.h).
#include "experiments/sim/reference_path.h"

#include <Eigen/LU>

#include "model/jacobian.h"
#include "model/kinematics.h"
#include "model/task_pose.h"

namespace lwr {

void setTaskOrientation(const Mat3& R, const Vec3& w, const Vec3& wd, const Mat3& R0, CartesianReference& out) {
  out.phi_rad = eulerZYX(R * R0.transpose());
  const Eigen::PartialPivLU<Mat3> T(eulerZYXRateMatrix(out.phi_rad));
  out.phid_rad_per_s = T.solve(w);
  out.phidd_rad_per_s2 = T.solve(wd - eulerZYXRateMatrixDot(out.phi_rad, out.phid_rad_per_s) * out.phid_rad_per_s);
}

PathTiming scenarioTiming(const TrajectoryConfig& t) {
  return t.timing == "path" ? PathTiming::Path : PathTiming::Segment;
}

std::vector<PathPoint> scenarioWaypoints(const Scenario& sc, const Vec3& p_start, const Mat3& R0) {
  std::vector<PathPoint> points{{0.0, p_start, Eigen::Quaterniond(R0)}};
  for (int i = 0; i < Scenario::kWaypoints; ++i) {
    const WaypointConfig& w = sc.waypointAt(i);
    if (!w.enabled) break;  // enabled ones are 1..N without gaps (validateTrajectory)
    const bool from_start = w.frame == "start";
    Mat3 R = Mat3::Identity();
    if (w.orientation == "rpy")
      R = (Eigen::AngleAxisd(w.rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(w.rpy[1], Vec3::UnitY()) *
           Eigen::AngleAxisd(w.rpy[0], Vec3::UnitX())).toRotationMatrix();
    else if (w.orientation == "quaternion")
      R = Eigen::Quaterniond(w.quaternion[0], w.quaternion[1], w.quaternion[2], w.quaternion[3])
              .normalized()
              .toRotationMatrix();
    if (w.orientation == "start") R = R0;
    else if (from_start) R = R * R0;
    points.push_back({w.time, from_start ? Vec3(p_start + w.position) : Vec3(w.position), Eigen::Quaterniond(R)});
  }
  return points;
}

WaypointReference::WaypointReference(WaypointPath path, const Mat3& R0, double rest_before_s)
    : path_(std::move(path)), R0_(R0), rest_before_s_(rest_before_s) {}

CartesianReference WaypointReference::at(double t_run_s) const {
  const PoseSample s = path_.at(t_run_s - rest_before_s_);
  CartesianReference r;
  r.p_m = s.p_m;
  r.pd_m_per_s = s.pd_m_per_s;
  r.pdd_m_per_s2 = s.pdd_m_per_s2;
  setTaskOrientation(s.q.toRotationMatrix(), s.w_rad_per_s, s.wd_rad_per_s2, R0_, r);
  return r;
}

JointReference::JointReference(const Model& model, JointMove move, const Mat3& R0, double rest_before_s)
    : model_(model), move_(std::move(move)), R0_(R0), rest_before_s_(rest_before_s) {}

CartesianReference JointReference::at(double t_run_s) const {
  const JointSample j = move_.at(t_run_s - rest_before_s_);
  const Mat6x7 J = flangeJacobian(model_, d_, j.q);  // runs the forward kinematics at q_d
  const Pose f = flangePose(model_, d_);
  const Vec6 twist = J * j.qd;
  const Vec6 accel = J * j.qdd + flangeJacobianDotTimesVelocity(model_, d_, j.q, j.qd);
  CartesianReference r;
  r.p_m = f.p;
  r.pd_m_per_s = twist.head<3>();
  r.pdd_m_per_s2 = accel.head<3>();
  setTaskOrientation(f.R, twist.tail<3>(), accel.tail<3>(), R0_, r);
  return r;
}

std::unique_ptr<Reference> makeReference(const Scenario& sc, const Model& model, const Vec3& start_m, const Mat3& R0) {
  const TrajectoryConfig& t = sc.trajectory;
  if (t.type == "waypoints")
    return std::make_unique<WaypointReference>(
        WaypointPath(scenarioWaypoints(sc, start_m, R0), scenarioTiming(t)), R0, t.rest_before);
  if (t.type == "joint")
    return std::make_unique<JointReference>(model, JointMove(t.q_initial, t.q_final, t.duration), R0,
                                            t.rest_before);
  return std::make_unique<LineTrajectory>(makeLineTrajectory(t, start_m));
}

}  // namespace lwr
