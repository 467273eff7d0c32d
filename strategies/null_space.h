#pragma once
// Null-space projectors for joint torques, De Luca & Ferrajoli 2008, sec. IV.
// Dynamically consistent (eqs. 17-19): N = I − Jᵀ H_M, H_M = Λ J M⁻¹,
// Λ = (J M⁻¹ Jᵀ)⁻¹, so that J M⁻¹ N = 0: N τ0 never changes the task
// acceleration. Pseudoinverse (the eq. 17 form with H = J#ᵀ): N = I − J# J,
// J# = Jᵀ (J Jᵀ)⁻¹; it removes the part of τ0 a task force could produce, but
// N τ0 does accelerate the task. (Eqs. 13-15 hold for any generalized inverse;
// it is the projector's form that gives consistency.)
#include <Eigen/Cholesky>
#include <string>

#include "model/types.h"

namespace lwr {

enum class NullProjector { Dynamic, PseudoInverse };

NullProjector parseNullProjector(const std::string& name);  // "dynamic" | "pinv"

template <int m>
Mat7 dynamicallyConsistentProjector(const Mat7& M, const Eigen::Matrix<double, m, kNumJoints>& J) {
  const Eigen::Matrix<double, kNumJoints, m> MinvJT = Eigen::LLT<Mat7>(M).solve(J.transpose());
  const Eigen::Matrix<double, m, m> Lambda_inv = J * MinvJT;
  const Eigen::Matrix<double, m, kNumJoints> H = Eigen::LLT<Eigen::Matrix<double, m, m>>(Lambda_inv).solve(MinvJT.transpose());
  return Mat7::Identity() - J.transpose() * H;
}

template <int m>
Mat7 pseudoinverseProjector(const Eigen::Matrix<double, m, kNumJoints>& J) {
  const Eigen::Matrix<double, m, m> JJT = J * J.transpose();
  const Eigen::Matrix<double, kNumJoints, m> Jpinv = J.transpose() * Eigen::LLT<Eigen::Matrix<double, m, m>>(JJT).solve(
                                                                        Eigen::Matrix<double, m, m>::Identity());
  return Mat7::Identity() - Jpinv * J;
}

}  // namespace lwr
