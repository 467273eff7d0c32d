#pragma once
// Compliant joint end stops of the plant (docs/model.md, "Joint end stops"):
// a one-sided spring-damper at each joint's position limits of the model
// file, as a force source of the Simbody plant (the implicit-armature plant
// takes no foreign Force element, so Simbody's MobilityLinearStop cannot be
// used). The controller does not model the stops: its observer sees the stop
// torque as an external torque, like a contact (docs/simulation.md).
//
// Law, with e = q - q_max > 0 beyond the upper limit (mirrored at q_min):
//   tau = -max(0, k e + d s(e) q̇),   s(e) = min(1, e / e_r),
// k = plant.stop_stiffness, d = plant.stop_damping, e_r = plant.stop_damping_ramp.
// The damping ramps in over e_r, so tau is continuous at the limit (a plain
// linear damper would jump by d q̇ there), and the max(0, ·) keeps the stop
// from ever pulling the joint back into it (no sticking while it leaves).
#include "model/plant_config.h"
#include "model/simbody_plant.h"
#include "model/types.h"

namespace lwr {

// One joint's stop torque (N·m) at q (rad), q̇ (rad/s), limits q_min < q_max.
double endStopTorque(const PlantConfig& stop, double q, double qd, double q_min, double q_max);
// The spring's potential ½ k e² beyond a limit (J); the damping stores none.
double endStopPotential(const PlantConfig& stop, double q, double q_min, double q_max);

class JointStops : public BodyForceSource {
 public:
  JointStops(const SimbodyPlant& plant, const LwrParameters& params, const PlantConfig& stop);

  // Every joint's stop torque (N·m) at q, q̇.
  Vec7 torque(const Vec7& q, const Vec7& qd) const;
  // The same from the state (Velocity stage).
  Vec7 torque(const SimTK::State& state) const { return torque(plant_.jointQ(state), plant_.jointU(state)); }
  // How far joint j (0-based) is inside its range, min(q - q_min, q_max - q)
  // (rad, < 0 in the stop); Position stage. The witness of the stop events.
  double margin(const SimTK::State& state, int j) const;
  double qMin(int j) const { return q_min_[j]; }
  double qMax(int j) const { return q_max_[j]; }

  void addBodyForces(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&) const override {}
  void addMobilityForces(const SimTK::State& state, SimTK::Vector& mobilityForces) const override;
  double potentialEnergy(const SimTK::State& state) const override;

 private:
  const SimbodyPlant& plant_;
  PlantConfig stop_;
  Vec7 q_min_, q_max_;
};

}  // namespace lwr
