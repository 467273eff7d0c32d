#pragma once
// The arm as a Simbody MultibodySystem: 7 MobilizedBody::Pin links whose body
// frames are the DH frames of the parameter file, gravity, the joint torques
// (a Force::DiscreteForces the controller writes, held between ticks), any
// further body-force sources (the contact model), and the reflected rotor
// inertias B, so that the plant moves as (M_link(q) + B) q̈ = Q, the paper's
// eq. (1). Simbody has no joint armature; two exact ways are offered:
//
// RotorModel::ImplicitArmature (default). One Force::Custom applies every
// force of the plant except gravity and the DiscreteForces, and adds the
// generalized force F_B = -B q̈ with q̈ = (M_link + B)⁻¹ Q, where Q is the sum
// of all applied generalized forces minus the bias C q̇ (all from Simbody's
// own operators: calcM, calcResidualForceIgnoringConstraints,
// multiplyBySystemJacobianTranspose). Simbody then solves
// M_link q̈' = Q + F_B, whose solution is q̈' = q̈ exactly. It needs every
// applied force to pass through this plant (initialize() refuses foreign
// Force elements). Its energy is Simbody's plus ½ q̇ᵀ B q̇.
//
// Beyond the arm (addPointMass): free point masses on three translational
// mobilities each (the body regions of contact/), after the links, so the
// joints keep mobilities 0..6. Their mass matrix block is decoupled from the
// arm's (both hang on Ground), but the armature solve takes the whole M + B
// with B zero on their mobilities, so nothing depends on that.
//
// RotorModel::ConstrainedBodies (reference). Rotor i is a thin disk,
// Inertia(B_i/2, B_i/2, B_i), on a ground-fixed Pin, tied to joint i by the
// velocity constraint u_rotor,i - u_i = 0 (one Constraint::Custom), so its
// kinetic energy is ½ B_i q̇_i². Exact too, but Simbody's constraint solve makes
// every realize(Acceleration) about 4× dearer (docs/performance.md).
//
// Include only from targets that link lwr_simbody (-UNDEBUG, docs/design.md sec. 9.1).
#include <Simbody.h>

#include <array>
#include <memory>
#include <vector>

#include "model/lwr_parameters.h"
#include "model/plant_config.h"
#include "model/types.h"

namespace lwr {

enum class RotorModel { ImplicitArmature, ConstrainedBodies };
// The plant section's rotor_model: "implicit" | "constrained" (std::invalid_argument otherwise).
RotorModel parseRotorModel(const std::string& name);

// A source of applied forces (the contact model, a disturbance), evaluated by
// the plant's force element at every dynamics realization.
class BodyForceSource {
 public:
  virtual ~BodyForceSource() = default;
  // Adds spatial forces (torque, force about each body origin, in Ground).
  virtual void addBodyForces(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const = 0;
  // Adds generalized forces (N·m, indexed like the system's mobilities).
  virtual void addMobilityForces(const SimTK::State&, SimTK::Vector&) const {}
  virtual double potentialEnergy(const SimTK::State& state) const = 0;
};

class SimbodyPlant {
 public:
  explicit SimbodyPlant(const LwrParameters& params, RotorModel rotors = RotorModel::ImplicitArmature);
  // The plant section of the scenario (docs/options.md).
  SimbodyPlant(const LwrParameters& params, const PlantConfig& plant);
  SimbodyPlant(const SimbodyPlant&) = delete;
  SimbodyPlant& operator=(const SimbodyPlant&) = delete;

  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  SimTK::SimbodyMatterSubsystem& matter() { return matter_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  SimTK::GeneralForceSubsystem& forces() { return forces_; }
  const SimTK::Force::Gravity& gravity() const { return gravity_; }
  // Joint torques and external test forces, held until changed.
  const SimTK::Force::DiscreteForces& actuation() const { return actuation_; }
  RotorModel rotorModel() const { return rotor_model_; }
  // Before initialize(): adds a body-force source (not owned; must outlive the plant).
  void addBodyForceSource(const BodyForceSource* source);

  // Before initialize(): a point mass of `mass_kg` on a MobilizedBody::Translation
  // from Ground at `rest_m` (world), so its q is its displacement from there
  // (m) and u its velocity (m/s); gravity does not act on it. Returns its index.
  SimTK::MobilizedBodyIndex addPointMass(double mass_kg, const Vec3& rest_m);
  int numPointMasses() const { return num_point_masses_; }

  // Link k (0-based) of the arm; its body frame is DH frame k+1.
  const SimTK::MobilizedBody& link(int k) const { return matter_.getMobilizedBody(link_index_[k]); }
  SimTK::MobilizedBodyIndex linkIndex(int k) const { return link_index_[k]; }
  bool hasRotor(int k) const { return rotor_index_[k].isValid(); }
  const SimTK::MobilizedBody& rotor(int k) const { return matter_.getMobilizedBody(rotor_index_[k]); }
  // The flange (task point) in link 7's body frame.
  SimTK::Vec3 flangeInLink7() const { return flange_in_link7_; }

  // Builds the topology once; returns the default state.
  const SimTK::State& initialize();

  // Sets joint q (rad) and q̇ (rad/s), and the rotor speeds equal to the joints'
  // (the constraint then holds exactly; rotor angles follow the joints too).
  void setJointState(SimTK::State& state, const Vec7& q, const Vec7& qd) const;
  Vec7 jointQ(const SimTK::State& state) const;
  Vec7 jointU(const SimTK::State& state) const;
  // Joint entries of a mobility-space vector (length nu of the whole system).
  Vec7 jointEntries(const SimTK::Vector& mobility) const;
  // Sets the joint torques (N·m) held by the actuation element.
  void setJointTorques(SimTK::State& state, const Vec7& tau) const;
  // Kinetic energy including the rotors, ½ q̇ᵀ (M_link + B) q̇ (J); needs Velocity stage.
  double kineticEnergy(const SimTK::State& state) const;
  // Gravity potential plus that of every body-force source (J); needs Position stage.
  double potentialEnergy(const SimTK::State& state) const;

 private:
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  SimTK::Force::DiscreteForces actuation_;
  RotorModel rotor_model_;
  Vec7 rotor_inertia_;
  std::vector<const BodyForceSource*> sources_;
  std::array<SimTK::MobilizedBodyIndex, kNumJoints> link_index_{};
  std::array<SimTK::MobilizedBodyIndex, kNumJoints> rotor_index_{};
  SimTK::Vec3 flange_in_link7_;
  int num_point_masses_ = 0;
  bool initialized_ = false;
};

}  // namespace lwr
