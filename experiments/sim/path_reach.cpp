// The IK walk of the start checks (see path_reach.h).
#include "experiments/sim/path_reach.h"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "model/jacobian.h"
#include "model/kinematics.h"

namespace lwr {
namespace {

constexpr double kPositionTolerance_m = 1e-3;        // the tolerances of task_completed (docs/schema.md)
constexpr double kOrientationTolerance_rad = M_PI / 180.0;
constexpr int kMaxIterations = 60;                    // per sample (warm-started: a few suffice)
constexpr double kConverged = 1e-7;                   // m, rad: far below the tolerances
constexpr int kBranchSeeds = 200;                     // seeds looking for another branch at a missed sample
constexpr int kBranchIterations = 150;
constexpr double kDamping2 = 1e-6;                    // DLS damping λ² (m², rad²)
constexpr double kMiddlePull = 0.3;                   // null-space step away from the limits, per iteration

struct Miss {
  double position_m, orientation_rad;
  bool within() const { return position_m <= kPositionTolerance_m && orientation_rad <= kOrientationTolerance_rad; }
};

Miss poseError(const Model& model, Data& d, const Vec3& p, const Mat3& R, Vec6& err) {
  const Pose f = flangePose(model, d);
  const Eigen::AngleAxisd rot(R * f.R.transpose());
  err << p - f.p, rot.angle() * rot.axis();
  return {err.head<3>().norm(), std::abs(rot.angle())};
}

// A pull of each joint away from its limits, for the null space of the
// task, so that the walk keeps the redundant joint inside its range where the
// line allows it: a gradient step on Σ x_j⁸ / 8, x_j = (q_j − m_j) / h_j (m, h
// the middle and half-width of the range), negligible in mid-range and steep
// near a limit. Zero for unbounded joints.
Vec7 towardsMiddle(const Vec7& q, const Vec7& lo, const Vec7& hi) {
  Vec7 z = Vec7::Zero();
  for (int j = 0; j < kNumJoints; ++j) {
    if (!std::isfinite(lo[j]) || !std::isfinite(hi[j])) continue;
    const double half = 0.5 * (hi[j] - lo[j]);
    const double x = (q[j] - 0.5 * (hi[j] + lo[j])) / half;
    z[j] = -kMiddlePull * std::pow(x, 7) / half;
  }
  return z;
}

// One damped least-squares step Δq = J⁺e + (I − J⁺J) z for the pose error
// `err`, z the pull towards the middle of the ranges, with the joints that
// would leave [lo, hi] moved onto their bound and taken out of the solve (an
// active set, grown until no free joint leaves its range).
Vec7 boundedStep(const Mat6x7& J, const Vec6& err, const Vec7& q, const Vec7& lo, const Vec7& hi) {
  std::array<bool, kNumJoints> locked{};
  const Vec7 z = towardsMiddle(q, lo, hi);
  Vec7 dq = Vec7::Zero();
  for (int pass = 0; pass <= kNumJoints; ++pass) {
    Mat6x7 Jf = J;
    Vec6 e = err;
    Vec7 zf = z;
    for (int j = 0; j < kNumJoints; ++j) {
      if (!locked[static_cast<std::size_t>(j)]) continue;
      e -= J.col(j) * dq[j];  // a locked joint moves exactly onto its bound
      Jf.col(j).setZero();
      zf[j] = 0.0;
    }
    const Eigen::Matrix<double, 6, 6> A = Jf * Jf.transpose() + kDamping2 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(A);
    const Vec7 free_step = Jf.transpose() * llt.solve(e) + zf - Jf.transpose() * llt.solve(Jf * zf);
    bool grown = false;
    for (int j = 0; j < kNumJoints; ++j) {
      if (locked[static_cast<std::size_t>(j)]) continue;
      dq[j] = free_step[j];
      const double to = q[j] + dq[j];
      if (to > hi[j] || to < lo[j]) {
        dq[j] = (to > hi[j] ? hi[j] : lo[j]) - q[j];
        locked[static_cast<std::size_t>(j)] = true;
        grown = true;
      }
    }
    if (!grown) break;
  }
  return dq;
}

// IK of the flange pose (p, R) from q (warm start, updated in place), q kept in [lo, hi].
Miss solve(const Model& model, Data& d, const Vec3& p, const Mat3& R, const Vec7& lo, const Vec7& hi, Vec7& q,
           int iterations) {
  Vec6 err;
  for (int it = 0; it < iterations; ++it) {
    const Mat6x7& J = flangeJacobian(model, d, q);
    const Miss miss = poseError(model, d, p, R, err);
    if (miss.position_m < kConverged && miss.orientation_rad < kConverged) break;
    const Vec7 dq = boundedStep(J, err, q, lo, hi);
    q += dq;
    if (dq.norm() < 1e-12) break;  // stuck (against a bound, or at the damped optimum)
  }
  forwardKinematics(model, d, q);
  return poseError(model, d, p, R, err);
}

// The first joint beyond its limits at q (0 if none).
int jointBeyond(const Vec7& q, const LwrParameters& plant) {
  for (int j = 0; j < kNumJoints; ++j)
    if (q[j] > plant.q_max_rad[j] || q[j] < plant.q_min_rad[j]) return j + 1;
  return 0;
}

// The plant that must follow the path.
struct Line {
  Model model;  // the plant's kinematics
  Vec7 lo, hi;  // its limits
  Data d;
};

// A configuration within the limits that reaches the pose at p, from
// deterministic pseudo-random seeds (the same draws on every machine).
bool anyBranch(Line& line, const Vec3& p, const Mat3& R, Vec7& q) {
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (int seed = 0; seed < kBranchSeeds; ++seed) {
    for (int j = 0; j < kNumJoints; ++j) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;  // Knuth's MMIX LCG
      const double u = static_cast<double>(state >> 11) * 0x1.0p-53;
      q[j] = line.lo[j] + u * (line.hi[j] - line.lo[j]);
    }
    if (solve(line.model, line.d, p, R, line.lo, line.hi, q, kBranchIterations).within()) return true;
  }
  return false;
}

// Sample s of the line missed by the walk from `warm`: which joint the same
// IK without the limits puts beyond them (0: none, or it misses too).
int jointNeededBeyond(Line& line, const Vec3& p, const Mat3& R, const Vec7& warm, const LwrParameters& plant, double& q_beyond) {
  const Vec7 inf = Vec7::Constant(std::numeric_limits<double>::infinity());
  Vec7 q = warm;
  if (!solve(line.model, line.d, p, R, -inf, inf, q, kMaxIterations).within()) return 0;
  const int joint = jointBeyond(q, plant);
  if (joint != 0) q_beyond = q[joint - 1];
  return joint;
}


}  // namespace

PathReach walkPoses(const std::vector<PoseTarget>& targets, const LwrParameters& plant, const Vec7& q_initial) {
  Line line{buildModel(plant), plant.q_min_rad, plant.q_max_rad, Data()};
  PathReach r;
  Vec7 q = q_initial;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const double s = targets[i].at;
    const Vec3& p = targets[i].p;
    const Mat3& R = targets[i].R;
    const Vec7 warm = q;
    const Miss m = solve(line.model, line.d, p, R, line.lo, line.hi, q, kMaxIterations);
    r.samples = static_cast<int>(i) + 1;
    if (m.within()) {
      r.s_reached_m = s;
      continue;
    }
    double q_beyond = 0.0;
    const int joint = jointNeededBeyond(line, p, R, warm, plant, q_beyond);
    if (anyBranch(line, p, R, q)) {  // reachable, but not by following the line from q_initial
      if (std::isnan(r.s_branch_m)) {
        r.s_branch_m = s;
        r.branch_joint = joint;
        r.branch_q_rad = q_beyond;
      }
      r.s_reached_m = s;
      continue;
    }
    r.reachable = false;
    r.s_missed_m = s;
    r.position_error_m = m.position_m;
    r.orientation_error_rad = m.orientation_rad;
    r.beyond_joint = joint;
    r.beyond_q_rad = q_beyond;
    break;
  }
  return r;
}


std::string branchNeed(const PathReach& r, const LwrParameters& plant) {
  if (r.branch_joint == 0) return "inside the joint limits";
  const int j = r.branch_joint - 1;
  char buf[160];
  std::snprintf(buf, sizeof buf, "joint %d would need %.4g rad, beyond its limits [%.6g, %.6g] rad", r.branch_joint,
                r.branch_q_rad, plant.q_min_rad[j], plant.q_max_rad[j]);
  return buf;
}

}  // namespace lwr
