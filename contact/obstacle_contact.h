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
#include "contact/contact_snapshot.h"
#include "contact/sphere_capsule.h"
#include "model/simbody_plant.h"

namespace lwr {

class ObstacleContact : public BodyForceSource {
 public:
  ObstacleContact(const SimbodyPlant& plant, const LwrParameters& params, const ObstacleConfig& sphere);


  // Signed gap of link k's capsule (m); needs Position stage. The witness of
  // the contact onset/loss events.
  double gap(const SimTK::State& state, int k) const;

  // Link k's penetration δ = -gap (m, < 0 apart), its rate δ̇ and, with
  // `acceleration` (Acceleration stage; else Velocity stage), δ̈, exact for
  // the moving segment (the witness of the contact's force rate).
  struct NormalMotion {
    double depth_m = 0.0, rate_m_per_s = 0.0, accel_m_per_s2 = 0.0;
  };
  NormalMotion normalMotion(const SimTK::State& state, int k, bool acceleration) const;
  const ObstacleConfig& sphere() const { return sphere_; }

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
