#pragma once
// Isolation, identification and localisation of a collision, online, from
// what the controller has: the residual r (eq. 7), the monitor's thresholds
// and verdict, its own kinematics and the link capsules of its model file
// (docs/pipeline.md; Haddadin, De Luca, Albu-Schäffer, IEEE T-RO 2017, sec. V).
// Never from the ground truth: the scores compare afterwards (analysis/).
//
// Each tick while the monitor detects (CollisionMonitor::detecting()):
//  1. isolation: j* = the last joint with |r_j| > r_low,j (the tick's
//     thresholds; the joint of the largest |r_j|/r_low,j if none, which only
//     the median spike filter allows). A force on link k moves joints 1..k
//     only, so the link is j* or beyond: beyond when the force's line of
//     action passes through (or near) the axes of joints j*+1..k, whose
//     residuals then vanish. Links j*..7 are all fitted (contact_fit.h); the
//     link is the most proximal one whose fit error is within
//     pipeline.isolation_margin (threshold units) of the smallest;
//  2. localisation: that fit's point p on the link's capsule;
//  3. identification: F̂ = (J_c(q)ᵀ)# r, the damped pseudo-inverse
//     (J_c J_cᵀ + λ² I)⁻¹ J_c r, λ = pipeline.damping (m), J_c the point
//     Jacobian of the link at p (pipeline.force_point fit) or at the middle
//     of its capsule's axis (midpoint).
//  4. classification: accidental collision or intentional contact from the
//     residual's frequency content (strategies/contact_classifier.h), updated
//     every tick, whether detecting or not.
// Not detecting, or pipeline.enabled false: link 0, class none and zero vectors.
#include <array>

#include "model/lwr_parameters.h"
#include "model/rigid_body_model.h"
#include "strategies/contact_classifier.h"
#include "strategies/contact_fit.h"
#include "strategies/pipeline_config.h"

namespace lwr {

class CollisionMonitor;

struct PipelineEstimate {
  int link = 0;                  // isolated link 1..7, 0 none
  int deepest_joint = 0;         // j*, 1..7 (0: none)
  Vec3 force_N = Vec3::Zero();   // F̂, world frame, on the robot
  Vec3 point_m = Vec3::Zero();   // p̂, world frame
  double fit_error = 0.0;        // the chosen fit's ‖W (r − J_cᵀ F)‖, threshold units
  ContactClass contact_class = ContactClass::None;  // step 4
};

enum class ForcePoint { Fit, Midpoint };
ForcePoint parseForcePoint(const std::string& name);  // "fit" | "midpoint"

// Steps 1-3 for a detected collision: r and the thresholds r_low (N*m, > 0)
// of this tick, `terms` the controller's kinematics at q (computeAllTerms).
PipelineEstimate estimateContact(const PipelineConfig& config, const Model& model, const Data& terms,
                                 const std::array<CollisionCapsule, kNumJoints>& capsules, const Vec7& r,
                                 const Vec7& r_low);

// F̂ = (J_c J_cᵀ + λ² I)⁻¹ J_c r for a point force at p on link `link` (0-based).
Vec3 identifyForce(const Data& terms, int link, const Vec3& p, const Vec7& r, double damping_m);

class CollisionPipeline {
 public:
  // Throws std::invalid_argument for a negative damping or margin, an unknown
  // force_point, a bad classification setting (ContactClassifier).
  CollisionPipeline(const PipelineConfig& config, const std::array<CollisionCapsule, kNumJoints>& capsules,
                    double control_period_s);
  // One tick, after the monitor's update of this tick.
  const PipelineEstimate& update(const Model& model, const Data& terms, const Vec7& r,
                                 const CollisionMonitor& monitor);
  const PipelineEstimate& estimate() const { return estimate_; }

 private:
  PipelineConfig config_;
  std::array<CollisionCapsule, kNumJoints> capsules_;
  ContactClassifier classifier_;
  PipelineEstimate estimate_;
};

}  // namespace lwr
