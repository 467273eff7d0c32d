#include "model/simbody_plant.h"

#include <Eigen/Cholesky>
#include <stdexcept>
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

SimTK::Transform toSimTK(const Pose& X) {
  return SimTK::Transform(SimTK::Rotation(toSimTK(X.R), true), toSimTK(X.p));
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

// Every body-force source of the plant, plus (ImplicitArmature) the rotor
// inertias as the implicit generalized force F_B = -B (M_link + B)⁻¹ Q.
class PlantForces : public SimTK::Force::Custom::Implementation {
 public:
  PlantForces(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::Force::Gravity& gravity,
              const SimTK::Force::DiscreteForces& actuation, const std::vector<const BodyForceSource*>& sources,
              const Vec7& rotor_inertia, bool implicit_armature)
      : matter_(matter), gravity_(gravity), actuation_(actuation), sources_(sources), B_(rotor_inertia),
        implicit_(implicit_armature) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    if (!implicit_ || B_.isZero()) {  // no armature to add: sources only
      for (const BodyForceSource* src : sources_) {
        src->addBodyForces(s, bodyForces);
        src->addMobilityForces(s, mobilityForces);
      }
      return;
    }
    // Q = τ + f_sources + Jᵀ(F_gravity + F_actuation + F_sources) − C q̇, in one
    // pass: the residual with q̈ = 0 is C q̇ minus every applied force.
    SimTK::Vector_<SimTK::SpatialVec> F = gravity_.getBodyForces(s);
    const SimTK::Vector_<SimTK::SpatialVec>& Fa = actuation_.getAllBodyForces(s);
    if (Fa.size() == F.size()) F += Fa;
    SimTK::Vector_<SimTK::SpatialVec> Fs(F.size(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
    for (const BodyForceSource* src : sources_) src->addBodyForces(s, Fs);
    bodyForces += Fs;
    F += Fs;
    SimTK::Vector applied(s.getNU(), 0.0), fs(s.getNU(), 0.0);
    for (const BodyForceSource* src : sources_) src->addMobilityForces(s, fs);
    mobilityForces += fs;
    applied += fs;
    const SimTK::Vector& tau = actuation_.getAllMobilityForces(s);
    if (tau.size() == applied.size()) applied += tau;
    SimTK::Vector residual;
    matter_.calcResidualForceIgnoringConstraints(s, applied, F, SimTK::Vector(), residual);
    const SimTK::Vector Q = -residual;
    SimTK::Matrix Ms;
    matter_.calcM(s, Ms);
    if (Ms.nrow() > kNumJoints) return addArmatureBeyondJoints(Ms, Q, mobilityForces);
    Mat7 A;
    Vec7 q;
    for (int i = 0; i < kNumJoints; ++i) {
      q[i] = Q[i];
      for (int j = 0; j < kNumJoints; ++j) A(i, j) = Ms(i, j);
    }
    A.diagonal() += B_;
    const Vec7 qdd = A.llt().solve(q);
    for (int i = 0; i < kNumJoints; ++i) mobilityForces[i] -= B_[i] * qdd[i];
  }

  // The same with more mobilities than joints (point masses after the
  // links): q̈ = (M + B̃)⁻¹ Q over all n mobilities, B̃ = diag(B, 0, ..., 0).
  // The 7-joint case above keeps its fixed-size solve, bit for bit.
  // Its matrices are workspace members: sized on the first call, reused by
  // every later force evaluation of the integrator.
  void addArmatureBeyondJoints(const SimTK::Matrix& Ms, const SimTK::Vector& Q, SimTK::Vector& mobilityForces) const {
    const int n = Ms.nrow();
    A_.resize(n, n);
    Q_.resize(n);
    for (int i = 0; i < n; ++i) {
      Q_[i] = Q[i];
      for (int j = 0; j < n; ++j) A_(i, j) = Ms(i, j);
    }
    A_.diagonal().head<kNumJoints>() += B_;
    llt_.compute(A_);
    qdd_ = llt_.solve(Q_);
    for (int i = 0; i < kNumJoints; ++i) mobilityForces[i] -= B_[i] * qdd_[i];
  }

  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double V = 0.0;
    for (const BodyForceSource* src : sources_) V += src->potentialEnergy(s);
    return V;
  }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  const SimTK::Force::Gravity& gravity_;
  const SimTK::Force::DiscreteForces& actuation_;
  const std::vector<const BodyForceSource*>& sources_;
  Vec7 B_;
  mutable Eigen::MatrixXd A_;  // addArmatureBeyondJoints' workspace
  mutable Eigen::VectorXd Q_, qdd_;
  mutable Eigen::LLT<Eigen::MatrixXd> llt_;
  bool implicit_;
};

}  // namespace

RotorModel parseRotorModel(const std::string& name) {
  if (name == "implicit") return RotorModel::ImplicitArmature;
  if (name == "constrained") return RotorModel::ConstrainedBodies;
  throw std::invalid_argument("plant.rotor_model: '" + name + "' is not allowed; allowed: implicit, constrained");
}

SimbodyPlant::SimbodyPlant(const LwrParameters& params, const PlantConfig& plant)
    : SimbodyPlant(params, parseRotorModel(plant.rotor_model)) {}

SimbodyPlant::SimbodyPlant(const LwrParameters& params, RotorModel rotors)
    : matter_(system_),
      forces_(system_),
      gravity_(forces_, matter_, toSimTK(params.gravity_m_per_s2)),
      actuation_(forces_, matter_),
      rotor_model_(rotors),
      rotor_inertia_(params.rotor_inertia_kg_m2) {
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
    // A URDF robot: F = joint frame k in the parent's body frame, and the
    // body frame is X_MB = body_in_joint[k] in M.
    const DhRow& dh = params.dh[k];
    const Transform X_MB =
        params.urdf_frames ? toSimTK(params.body_in_joint[k])
                           : Transform(Rotation(dh.theta_offset_rad, ZAxis)) * Transform(SimTK::Vec3(0, 0, dh.d_m)) *
                                 Transform(SimTK::Vec3(dh.a_m, 0, 0)) * Transform(Rotation(dh.alpha_rad, XAxis));
    const Transform X_PF = params.urdf_frames ? toSimTK(params.joint_in_parent[k]) : Transform();
    MobilizedBody::Pin pin(parent, X_PF, body, ~X_MB);
    link_index_[k] = pin.getMobilizedBodyIndex();
    parent = pin;
  }
  flange_in_link7_ = params.urdf_frames ? toSimTK(params.task_in_link7.p) : SimTK::Vec3(0, 0, params.flange_offset_m);
  if (rotor_model_ == RotorModel::ImplicitArmature) return;
  std::vector<MobilizedBody> joints, rotor_bodies;
  for (int k = 0; k < kNumJoints; ++k) {
    const double B = params.rotor_inertia_kg_m2[k];
    if (B <= 0.0) continue;
    // Simbody rejects a massless body with inertia; the rotor's mass sits on
    // its ground-fixed axis, so it adds no generalized force.
    Body::Rigid disk(MassProperties(1.0, SimTK::Vec3(0), Inertia(B / 2, B / 2, B)));
    MobilizedBody::Pin rotor(matter_.Ground(), Transform(), disk, Transform());
    rotor_index_[k] = rotor.getMobilizedBodyIndex();
    joints.push_back(matter_.getMobilizedBody(link_index_[k]));
    rotor_bodies.push_back(rotor);
  }
  if (!joints.empty()) Constraint::Custom(new RotorSpeedConstraint(matter_, joints, rotor_bodies));
}

SimTK::MobilizedBodyIndex SimbodyPlant::addPointMass(double mass_kg, const Vec3& rest_m) {
  using namespace SimTK;
  if (initialized_) throw std::logic_error("SimbodyPlant::addPointMass after initialize()");
  // A translation-only body: its rotational inertia never enters the dynamics.
  Body::Rigid body(MassProperties(mass_kg, SimTK::Vec3(0), Inertia(0)));
  MobilizedBody::Translation mass(matter_.Ground(), Transform(toSimTK(rest_m)), body, Transform());
  gravity_.setDefaultBodyIsExcluded(mass.getMobilizedBodyIndex(), true);
  ++num_point_masses_;
  return mass.getMobilizedBodyIndex();
}

void SimbodyPlant::addBodyForceSource(const BodyForceSource* source) {
  if (initialized_) throw std::logic_error("SimbodyPlant::addBodyForceSource after initialize()");
  sources_.push_back(source);
}

const SimTK::State& SimbodyPlant::initialize() {
  if (!initialized_) {
    SimTK::Force::Custom(forces_, new PlantForces(matter_, gravity_, actuation_, sources_, rotor_inertia_,
                                                  rotor_model_ == RotorModel::ImplicitArmature));
    // The implicit armature must see every applied force: gravity, actuation and itself.
    if (rotor_model_ == RotorModel::ImplicitArmature && forces_.getNumForces() != 3)
      throw std::logic_error(
          "SimbodyPlant: with RotorModel::ImplicitArmature every force must go through the plant "
          "(actuation() or addBodyForceSource()); found a foreign Force element");
    initialized_ = true;
  }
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

void SimbodyPlant::setJointTorques(SimTK::State& state, const Vec7& tau) const {
  for (int k = 0; k < kNumJoints; ++k) actuation_.setOneMobilityForce(state, link(k), SimTK::MobilizerUIndex(0), tau[k]);
}

double SimbodyPlant::kineticEnergy(const SimTK::State& state) const {
  double T = matter_.calcKineticEnergy(state);
  if (rotor_model_ == RotorModel::ImplicitArmature) {
    const Vec7 u = jointU(state);
    T += 0.5 * u.dot(rotor_inertia_.cwiseProduct(u));
  }
  return T;
}

double SimbodyPlant::potentialEnergy(const SimTK::State& state) const {
  return system_.calcPotentialEnergy(state);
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

}  // namespace lwr
