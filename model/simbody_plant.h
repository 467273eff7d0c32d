#pragma once
// The arm as a Simbody MultibodySystem: 7 MobilizedBody::Pin links whose body
// frames are the DH frames of the parameter file, gravity, and one rotor body
// per joint carrying the reflected rotor inertia B_i.
//
// Rotors (Simbody has no joint armature): rotor i is a thin disk,
// Inertia(B_i/2, B_i/2, B_i), on a ground-fixed Pin, tied to joint i by the
// velocity constraint u_rotor,i - u_i = 0 (one Constraint::Custom for all
// joints). Its kinetic energy is then exactly ½ B_i q̇_i², so the plant's
// joint-space inertia is M_link(q) + B, the paper's eq. (1). The rotor's
// angle is irrelevant (nothing depends on it), so the constraint is on speeds
// only and needs no position projection.
//
// Include only from targets that link lwr_simbody (-UNDEBUG, build-notes item 1).
#include <Simbody.h>

#include <array>
#include <memory>

#include "model/lwr_parameters.h"
#include "model/types.h"

namespace lwr {

class SimbodyPlant {
 public:
  explicit SimbodyPlant(const LwrParameters& params);
  SimbodyPlant(const SimbodyPlant&) = delete;
  SimbodyPlant& operator=(const SimbodyPlant&) = delete;

  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  SimTK::SimbodyMatterSubsystem& matter() { return matter_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  SimTK::GeneralForceSubsystem& forces() { return forces_; }
  const SimTK::Force::Gravity& gravity() const { return gravity_; }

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
  // Rotor entries (zero where a joint has no rotor).
  Vec7 rotorEntries(const SimTK::Vector& mobility) const;

 private:
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::Force::Gravity gravity_;
  std::array<SimTK::MobilizedBodyIndex, kNumJoints> link_index_{};
  std::array<SimTK::MobilizedBodyIndex, kNumJoints> rotor_index_{};
  SimTK::Vec3 flange_in_link7_;
  bool initialized_ = false;
};

}  // namespace lwr
