#pragma once
// The obstacle sphere against every link capsule, as a body-force source of
// the Simbody plant, and the ground-truth contact record (docs/schema.md).
//
// Adjacent capsules overlap in the sphere around their shared joint. When two
// adjacent links both penetrate, only the deeper one acts (ties: the lower
// link). Where the obstacle presses on the shared joint sphere both capsules
// give the same δ, normal and point, so the force stays continuous across the
// switch. The base is not a contact body; the link-6 sphere is a zero-length
// capsule and the flange cylinder a capsule on its axis (model file).
#include <array>

#include "contact/sphere_capsule.h"
#include "model/simbody_plant.h"

namespace lwr {

struct LinkContact {
  double gap_m = 0.0;                     // signed surface distance (< 0 penetrating)
  bool active = false;                    // this link's force acts
  double penetration_m = 0.0;             // δ, 0 when inactive
  double penetration_rate_m_per_s = 0.0;  // δ̇, 0 when inactive
  double normal_force_N = 0.0;
  Vec3 point_m = Vec3::Zero();  // world, 0 when inactive
  Vec3 force_N = Vec3::Zero();  // world, on the robot
  Vec3 point_velocity_m_per_s = Vec3::Zero();  // of the link's material point at point_m
};

struct ContactSnapshot {
  std::array<LinkContact, kNumJoints> links{};
  Vec3 total_force_N = Vec3::Zero();
  int strongest_link = -1;  // 0-based link with the largest force, -1 none
};

class ObstacleContact : public BodyForceSource {
 public:
  ObstacleContact(const SimbodyPlant& plant, const LwrParameters& params, const ObstacleConfig& sphere);


  // Signed gap of link k's capsule (m); needs Position stage. The witness of
  // the contact onset/loss events.
  double gap(const SimTK::State& state, int k) const;

  // Every link's contact; needs Velocity stage.
  ContactSnapshot evaluate(const SimTK::State& state) const;

  // τ_K = Σ_K J_Kᵀ F_K (N·m), eq. (4), with Simbody's Jacobian transpose.
  Vec7 jointTorques(const SimTK::State& state, const ContactSnapshot& snapshot) const;

  void addBodyForces(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const override;
  double potentialEnergy(const SimTK::State& state) const override;

 private:
  CapsuleGeometry geometry(const SimTK::State& state, int k) const;
  // Which links act, by the deeper-of-adjacent rule, from the raw gaps.
  static std::array<bool, kNumJoints> activeLinks(const std::array<double, kNumJoints>& gaps);

  const SimbodyPlant& plant_;
  ObstacleConfig sphere_;
  std::array<CollisionCapsule, kNumJoints> capsules_;
};

}  // namespace lwr
