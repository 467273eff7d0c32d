#pragma once
// The obstacles (up to kMaxObstacles, each a sphere, capsule, box or
// half-space with its own Hunt-Crossley law and motion) against every link
// capsule, as a body-force source of the Simbody plant, and the ground-truth
// contact record (docs/schema.md). Frictionless: each force is along the
// contact normal (docs/simulation.md, "Obstacles").
//
// Adjacent capsules overlap around their shared joint. When two adjacent
// links both penetrate the same obstacle, the shallower one's contact is
// dropped (ties: the lower link's is kept) only if its deepest point (its
// axis point minus r times the normal) lies inside the deeper link's capsule
// (within 1 µm): then both measure the same overlap, which the deeper one
// carries. Where the obstacle presses on the shared joint sphere both
// capsules give the same δ, normal and point, so the force stays continuous
// across the switch (the earlier rule, "only the deeper of two adjacent
// links acts", inside that ball). Two contacts at distant points of the two
// links (a table under the forearm and the wrist) both act. Obstacles do not
// interact with one another; their forces add. The base is not a contact
// body; the link-6 sphere is a zero-length capsule and the flange cylinder a
// capsule on its axis (model file).
//
// A body region (`obstacle.region`, `obstacle.region_support`; docs/simulation.md,
// "Body regions"), after ISO/TS 15066's two-body model: with support `free`
// or `anchored` the obstacle is a point mass m_H of the plant (three
// translational mobilities: the contact normal need not be the approach
// direction, and a point mass takes all of the force where a slider would
// absorb its sideways part), its centre the body's position; `anchored` adds
// a spring and damper to the set-point of the obstacle's motion. With any
// support but `rigid` the contact law is the region's linear spring k_H
// (compression only, undamped). Each contact force acts on the robot and,
// opposite, on the body.
#include <array>
#include <vector>

#include "contact/contact_snapshot.h"
#include "contact/obstacle_motion.h"
#include "contact/obstacle_shapes.h"
#include "contact/sphere_capsule.h"
#include "model/simbody_plant.h"

namespace lwr {

class ObstacleContact : public BodyForceSource {
 public:
  // The enabled obstacles of `obstacles` (obstacle i at index i).
  // Adds the point masses of free or anchored body regions to `plant`
  // (before plant.initialize()).
  ObstacleContact(SimbodyPlant& plant, const LwrParameters& params,
                  const std::array<ObstacleConfig, kMaxObstacles>& obstacles);
  // One obstacle, as obstacle 1.
  ObstacleContact(SimbodyPlant& plant, const LwrParameters& params, const ObstacleConfig& obstacle);

  // Whether obstacle i is a point mass of the plant (region_support free or
  // anchored), and its mobilized body.
  bool hasBody(int i) const { return body_[static_cast<std::size_t>(i)].isValid(); }
  const SimTK::MobilizedBody& body(int i) const;
  // The point masses' initial positions and velocities: the motion's offset
  // at t = 0 and (free) obstacle.velocity or (anchored) the motion's velocity at t = 0.
  void setInitialState(SimTK::State& state) const;
  // Obstacle i's translation from obstacle.center and its rates at the
  // state's time: its motion's, or its body's (acceleration only at
  // Acceleration stage, with `acceleration`).
  ObstacleKinematics kinematics(const SimTK::State& state, int i, bool acceleration = false) const;

  // Signed gap of link k's capsule to the nearest obstacle (m); needs Position
  // stage. The witness of the contact onset/loss events.
  double gap(const SimTK::State& state, int k) const;

  // Link k's penetration δ = -gap into obstacle i (m, < 0 apart), its rate δ̇
  // and, with `acceleration` (Acceleration stage; else Velocity stage), δ̈:
  // exact for a sphere (moving or not); for the other shapes δ̇ = -n·(v_p - v_o)
  // exactly and δ̈ = -n·(a_p - a_o) without the normal's turn (the witness of
  // the contact's force rate at a peak, used with damping only).
  struct NormalMotion {
    double depth_m = 0.0, rate_m_per_s = 0.0, accel_m_per_s2 = 0.0;
  };
  NormalMotion normalMotion(const SimTK::State& state, int i, int k, bool acceleration) const;
  NormalMotion normalMotion(const SimTK::State& state, int k, bool acceleration) const {
    return normalMotion(state, first_, k, acceleration);
  }
  // The configuration of obstacle i (present or not), and whether it is present.
  const ObstacleConfig& obstacle(int i) const { return configs_[static_cast<std::size_t>(i)]; }
  bool present(int i) const { return present_[static_cast<std::size_t>(i)]; }
  // Whether some present obstacle has Hunt-Crossley damping (the force rate needs δ̈).
  bool damped() const { return damped_; }

  // Every link's contact with every obstacle; needs Velocity stage.
  ContactSnapshot evaluate(const SimTK::State& state) const;

  // τ_K = Σ_K J_Kᵀ F_K (N·m), eq. (4), with Simbody's Jacobian transpose.
  Vec7 jointTorques(const SimTK::State& state, const ContactSnapshot& snapshot) const;

  void addBodyForces(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const override;
  double potentialEnergy(const SimTK::State& state) const override;

 private:
  // The region bodies' forces besides the contacts: the anchor springs (and
  // their potential energy).
  void addAnchorForces(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const;
  double anchorEnergy(const SimTK::State& state) const;
  void addRegionBodies(SimbodyPlant& plant);
  bool moves(int i) const { return hasBody(i) || motion_[static_cast<std::size_t>(i)].moving(); }
  struct Segment {
    Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  };
  using Segments = std::array<Segment, kNumJoints>;
  Segment segment(const SimTK::State& state, int k) const;
  Segments segments(const SimTK::State& state) const;
  ObstacleShape shapeAt(int i, const SimTK::State& state) const;
  // Obstacle i against every link: geometry and which links act.
  struct Contacts {
    std::array<CapsuleGeometry, kNumJoints> geo;
    std::array<bool, kNumJoints> active{};
  };
  Contacts contacts(int i, const SimTK::State& state, const Segments& seg) const;
  void evaluateObstacle(const SimTK::State& state, int i, const Segments& seg, ObstacleRecord& rec) const;
  static void combine(ContactSnapshot& snap);

  const SimbodyPlant& plant_;
  std::array<ObstacleConfig, kMaxObstacles> configs_;
  std::array<bool, kMaxObstacles> present_{};
  std::vector<ObstacleMotion> motion_;  // one per obstacle
  std::vector<ObstacleShape> shapes_;   // one per obstacle, at rest (shapeAt moves it)
  std::array<CollisionCapsule, kNumJoints> capsules_;
  std::array<SimTK::MobilizedBodyIndex, kMaxObstacles> body_{};  // valid: a free or anchored region
  int first_ = 0;  // the first present obstacle
  bool damped_ = false;
};

}  // namespace lwr
