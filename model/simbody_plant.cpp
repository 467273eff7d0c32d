#include "model/simbody_plant.h"

#include <vector>

namespace lwr {
namespace {

SimTK::Vec3 toSimTK(const Vec3& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

SimTK::Mat33 toSimTK(const Mat3& m) {
  SimTK::Mat33 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m(i, j);
  return out;
}

// u_rotor,i - u_joint,i = 0 for every joint that has a rotor.
class RotorSpeedConstraint : public SimTK::Constraint::Custom::Implementation {
 public:
  RotorSpeedConstraint(SimTK::SimbodyMatterSubsystem& matter, const std::vector<SimTK::MobilizedBody>& joints,
                       const std::vector<SimTK::MobilizedBody>& rotors)
      : Implementation(matter, 0, static_cast<int>(joints.size()), 0) {
    for (std::size_t i = 0; i < joints.size(); ++i) {
      joint_.push_back(addConstrainedMobilizer(joints[i]));
      rotor_.push_back(addConstrainedMobilizer(rotors[i]));
    }
  }
  Implementation* clone() const override { return new RotorSpeedConstraint(*this); }

  void calcVelocityErrors(const SimTK::State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& u,
                          SimTK::Array_<SimTK::Real>& verr) const override {
    for (std::size_t i = 0; i < joint_.size(); ++i)
      verr[i] = getOneU(s, u, rotor_[i], SimTK::MobilizerUIndex(0)) - getOneU(s, u, joint_[i], SimTK::MobilizerUIndex(0));
  }

  void calcVelocityDotErrors(const SimTK::State& s,
                             const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& udot,
                             SimTK::Array_<SimTK::Real>& vaerr) const override {
    for (std::size_t i = 0; i < joint_.size(); ++i)
      vaerr[i] = getOneUDot(s, udot, rotor_[i], SimTK::MobilizerUIndex(0)) -
                 getOneUDot(s, udot, joint_[i], SimTK::MobilizerUIndex(0));
  }

  // Constraint forces Gᵀλ with G = ∂verr/∂u.
  void addInVelocityConstraintForces(const SimTK::State& s, const SimTK::Array_<SimTK::Real>& lambda,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& f) const override {
    for (std::size_t i = 0; i < joint_.size(); ++i) {
      addInOneMobilityForce(s, rotor_[i], SimTK::MobilizerUIndex(0), lambda[i], f);
      addInOneMobilityForce(s, joint_[i], SimTK::MobilizerUIndex(0), -lambda[i], f);
    }
  }

 private:
  std::vector<SimTK::ConstrainedMobilizerIndex> joint_, rotor_;
};

}  // namespace

SimbodyPlant::SimbodyPlant(const LwrParameters& params)
    : matter_(system_), forces_(system_), gravity_(forces_, matter_, toSimTK(params.gravity_m_per_s2)) {
  using namespace SimTK;
  // Build-notes item 4: many plants run in parallel, one per thread.
  forces_.setNumberOfThreads(1);
  MobilizedBody parent = matter_.Ground();
  for (int k = 0; k < kNumJoints; ++k) {
    const LinkInertial& li = params.links[k];
    const SimTK::Vec3 com = toSimTK(li.com_m);
    Body::Rigid body(MassProperties(li.mass_kg, com, Inertia(toSimTK(li.inertia_com_kg_m2)).shiftFromMassCenter(com, li.mass_kg)));
    // Pin: X_FM = Rz(q). F = the parent's DH frame (identity in the parent body);
    // the child's DH frame is F * Rz(q + theta) * Tz(d) Tx(a) Rx(alpha), so the
    // mobilizer frame M in the child body is the inverse of
    // Rz(theta) Tz(d) Tx(a) Rx(alpha).
    const DhRow& dh = params.dh[k];
    const Transform X_MB = Transform(Rotation(dh.theta_offset_rad, ZAxis)) * Transform(SimTK::Vec3(0, 0, dh.d_m)) *
                           Transform(SimTK::Vec3(dh.a_m, 0, 0)) * Transform(Rotation(dh.alpha_rad, XAxis));
    MobilizedBody::Pin pin(parent, Transform(), body, ~X_MB);
    link_index_[k] = pin.getMobilizedBodyIndex();
    parent = pin;
  }
  std::vector<MobilizedBody> joints, rotors;
  for (int k = 0; k < kNumJoints; ++k) {
    const double B = params.rotor_inertia_kg_m2[k];
    if (B <= 0.0) continue;
    // Simbody rejects a massless body with inertia; the rotor's mass sits on
    // its ground-fixed axis, so it adds no generalized force.
    Body::Rigid disk(MassProperties(1.0, SimTK::Vec3(0), Inertia(B / 2, B / 2, B)));
    MobilizedBody::Pin rotor(matter_.Ground(), Transform(), disk, Transform());
    rotor_index_[k] = rotor.getMobilizedBodyIndex();
    joints.push_back(matter_.getMobilizedBody(link_index_[k]));
    rotors.push_back(rotor);
  }
  if (!joints.empty()) Constraint::Custom(new RotorSpeedConstraint(matter_, joints, rotors));
  flange_in_link7_ = SimTK::Vec3(0, 0, params.flange_offset_m);
}

const SimTK::State& SimbodyPlant::initialize() {
  initialized_ = true;
  return system_.realizeTopology();
}

void SimbodyPlant::setJointState(SimTK::State& state, const Vec7& q, const Vec7& qd) const {
  for (int k = 0; k < kNumJoints; ++k) {
    link(k).setOneQ(state, 0, q[k]);
    link(k).setOneU(state, 0, qd[k]);
    if (hasRotor(k)) {
      rotor(k).setOneQ(state, 0, q[k]);
      rotor(k).setOneU(state, 0, qd[k]);
    }
  }
}

Vec7 SimbodyPlant::jointQ(const SimTK::State& state) const {
  Vec7 q;
  for (int k = 0; k < kNumJoints; ++k) q[k] = link(k).getOneQ(state, 0);
  return q;
}

Vec7 SimbodyPlant::jointU(const SimTK::State& state) const {
  Vec7 u;
  for (int k = 0; k < kNumJoints; ++k) u[k] = link(k).getOneU(state, 0);
  return u;
}

Vec7 SimbodyPlant::jointEntries(const SimTK::Vector& mobility) const {
  // Links are added first, one u each, so joint k's u index is k.
  Vec7 out;
  for (int k = 0; k < kNumJoints; ++k) out[k] = mobility[k];
  return out;
}

Vec7 SimbodyPlant::rotorEntries(const SimTK::Vector& mobility) const {
  Vec7 out = Vec7::Zero();
  int next = kNumJoints;  // rotors follow the links in mobilized-body order
  for (int k = 0; k < kNumJoints; ++k)
    if (hasRotor(k)) out[k] = mobility[next++];
  return out;
}

}  // namespace lwr
