#include "strategies/collision_pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "model/jacobian.h"
#include "strategies/collision_monitor.h"

namespace lwr {
namespace {

// j*, 0-based: the last joint above its threshold, else the largest |r_j|/r_low,j.
int deepestJoint(const Vec7& r, const Vec7& r_low) {
  for (int j = kNumJoints - 1; j >= 0; --j)
    if (std::abs(r[j]) > r_low[j]) return j;
  int best = 0;
  (r.cwiseAbs().array() / r_low.array()).maxCoeff(&best);
  return best;
}

}  // namespace

ForcePoint parseForcePoint(const std::string& name) {
  if (name == "fit") return ForcePoint::Fit;
  if (name == "midpoint") return ForcePoint::Midpoint;
  throw std::invalid_argument("pipeline.force_point: '" + name + "'; allowed: fit | midpoint");
}

Vec3 identifyForce(const Data& terms, int link, const Vec3& p, const Vec7& r, double damping_m) {
  const Mat3x7 J = linkPointJacobian(terms, link, p);
  Mat3 A = J * J.transpose();
  A.diagonal().array() += damping_m * damping_m;
  return A.ldlt().solve(J * r);
}

PipelineEstimate estimateContact(const PipelineConfig& config, const Model& model, const Data& terms,
                                 const std::array<CollisionCapsule, kNumJoints>& capsules, const Vec7& r,
                                 const Vec7& r_low) {
  PipelineEstimate est;
  const int j_star = deepestJoint(r, r_low);
  est.deepest_joint = j_star + 1;
  const WorldCapsules world = placeCapsules(model, terms, capsules);
  const Vec7 weights = r_low.cwiseInverse();
  std::array<ContactFit, kNumJoints> fits{};
  double best_error = std::numeric_limits<double>::infinity();
  for (int k = j_star; k < kNumJoints; ++k) {
    fits[static_cast<std::size_t>(k)] = fitContactOnLink(terms, world, k, r, weights);
    if (fits[static_cast<std::size_t>(k)].valid) best_error = std::min(best_error, fits[static_cast<std::size_t>(k)].error);
  }
  if (!std::isfinite(best_error)) return est;  // no exposed point on any candidate
  int link = j_star;
  while (!fits[static_cast<std::size_t>(link)].valid ||
         fits[static_cast<std::size_t>(link)].error > best_error + config.isolation_margin)
    ++link;
  const ContactFit& fit = fits[static_cast<std::size_t>(link)];
  est.link = link + 1;
  est.point_m = fit.point_m;
  est.fit_error = fit.error;
  const WorldCapsule& cap = world[static_cast<std::size_t>(link)];
  const Vec3 at = config.force_point == "midpoint" ? Vec3(0.5 * (cap.a + cap.b)) : fit.point_m;
  est.force_N = identifyForce(terms, link, at, r, config.damping);
  return est;
}

CollisionPipeline::CollisionPipeline(const PipelineConfig& config,
                                     const std::array<CollisionCapsule, kNumJoints>& capsules,
                                     double control_period_s)
    : config_(config), capsules_(capsules), classifier_(config, control_period_s) {
  if (!(config.damping >= 0.0)) throw std::invalid_argument("pipeline.damping must be >= 0");
  if (!(config.isolation_margin >= 0.0)) throw std::invalid_argument("pipeline.isolation_margin must be >= 0");
  parseForcePoint(config.force_point);
}

const PipelineEstimate& CollisionPipeline::update(const Model& model, const Data& terms, const Vec7& r,
                                                  const CollisionMonitor& monitor) {
  estimate_ = PipelineEstimate{};
  if (!config_.enabled) return estimate_;
  if (monitor.detecting()) estimate_ = estimateContact(config_, model, terms, capsules_, r, monitor.thresholds());
  estimate_.contact_class = classifier_.update(r, monitor.thresholds(), monitor.detecting());
  return estimate_;
}

}  // namespace lwr
