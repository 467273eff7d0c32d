#include "experiments/sim/inverse_kinematics.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "model/jacobian.h"
#include "model/kinematics.h"

namespace lwr {

IkResult solveFlangePose(const Model& model, const Vec3& p_target_m, const Mat3& R_target, const Vec7& q_seed,
                         int max_iterations, double tolerance) {
  Data data;
  IkResult res;
  res.q = q_seed;
  const double lambda2 = 1e-4;  // damping (m², rad²)
  for (res.iterations = 0; res.iterations < max_iterations; ++res.iterations) {
    const Mat6x7& J = flangeJacobian(model, data, res.q);
    const Pose f = flangePose(model, data);
    const Eigen::AngleAxisd err_rot(R_target * f.R.transpose());
    Vec6 err;
    err << p_target_m - f.p, err_rot.angle() * err_rot.axis();
    res.position_error_m = err.head<3>().norm();
    res.orientation_error_rad = std::abs(err_rot.angle());
    if (err.norm() < tolerance) {
      res.converged = true;
      break;
    }
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 7, 6> Jpinv = J.transpose() * JJt.llt().solve(Eigen::Matrix<double, 6, 6>::Identity());
    const Mat7 N = Mat7::Identity() - Jpinv * J;
    res.q += Jpinv * err + 0.1 * N * (q_seed - res.q);
  }
  // Revolute joints: report the angles in (−π, π] (same pose).
  for (int j = 0; j < kNumJoints; ++j) res.q[j] = std::atan2(std::sin(res.q[j]), std::cos(res.q[j]));
  return res;
}

}  // namespace lwr
