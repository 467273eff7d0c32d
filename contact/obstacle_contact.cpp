#include "contact/obstacle_contact.h"

#include <algorithm>
#include <cmath>

namespace lwr {
namespace {

Vec3 toEigen(const SimTK::Vec3& v) { return Vec3(v[0], v[1], v[2]); }
SimTK::Vec3 toSimTK(const Vec3& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

}  // namespace

ObstacleContact::ObstacleContact(const SimbodyPlant& plant, const LwrParameters& params, const ObstacleConfig& sphere)
    : plant_(plant), sphere_(sphere), capsules_(params.capsules) {}

CapsuleGeometry ObstacleContact::geometry(const SimTK::State& state, int k) const {
  const SimTK::MobilizedBody& body = plant_.link(k);
  const CollisionCapsule& c = capsules_[k];
  const Vec3 a = toEigen(body.findStationLocationInGround(state, toSimTK(c.p0_m)));
  const Vec3 b = toEigen(body.findStationLocationInGround(state, toSimTK(c.p1_m)));
  return sphereCapsuleGeometry(sphere_, a, b, c.radius_m);
}

double ObstacleContact::gap(const SimTK::State& state, int k) const { return geometry(state, k).gap_m; }

std::array<bool, kNumJoints> ObstacleContact::activeLinks(const std::array<double, kNumJoints>& gaps) {
  std::array<bool, kNumJoints> active{};
  for (int k = 0; k < kNumJoints; ++k) {
    const double depth = -gaps[k];
    const bool deeper_below = k > 0 && -gaps[k - 1] >= depth;         // ties go to the lower link
    const bool deeper_above = k + 1 < kNumJoints && -gaps[k + 1] > depth;
    active[k] = depth > 0.0 && !deeper_below && !deeper_above;
  }
  return active;
}

ContactSnapshot ObstacleContact::evaluate(const SimTK::State& state) const {
  std::array<CapsuleGeometry, kNumJoints> geo;
  std::array<double, kNumJoints> gaps{};
  for (int k = 0; k < kNumJoints; ++k) {
    geo[k] = geometry(state, k);
    gaps[k] = geo[k].gap_m;
  }
  const std::array<bool, kNumJoints> active = activeLinks(gaps);
  ContactSnapshot snap;
  double strongest = 0.0;
  for (int k = 0; k < kNumJoints; ++k) {
    LinkContact& lc = snap.links[k];
    lc.gap_m = gaps[k];
    if (!active[k]) continue;
    const SimTK::MobilizedBody& body = plant_.link(k);
    const SimTK::Vec3 station = body.findStationAtGroundPoint(state, toSimTK(geo[k].point_m));
    lc.active = true;
    lc.penetration_m = -gaps[k];
    lc.point_m = geo[k].point_m;
    lc.point_velocity_m_per_s = toEigen(body.findStationVelocityInGround(state, station));
    // δ = R + r - |axis point - centre|; the material point at the contact
    // point has the axis point's velocity component along the normal.
    lc.penetration_rate_m_per_s = -geo[k].normal.dot(lc.point_velocity_m_per_s);
    lc.normal_force_N = huntCrossleyForce(sphere_, lc.penetration_m, lc.penetration_rate_m_per_s);
    lc.force_N = lc.normal_force_N * geo[k].normal;
    snap.total_force_N += lc.force_N;
    if (lc.normal_force_N > strongest) {
      strongest = lc.normal_force_N;
      snap.strongest_link = k;
    }
  }
  return snap;
}

void ObstacleContact::addBodyForces(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
  const ContactSnapshot snap = evaluate(state);
  for (int k = 0; k < kNumJoints; ++k) {
    const LinkContact& lc = snap.links[k];
    if (!lc.active || lc.normal_force_N == 0.0) continue;
    const SimTK::MobilizedBody& body = plant_.link(k);
    const SimTK::Vec3 station = body.findStationAtGroundPoint(state, toSimTK(lc.point_m));
    body.applyForceToBodyPoint(state, station, toSimTK(lc.force_N), bodyForces);
  }
}

double ObstacleContact::potentialEnergy(const SimTK::State& state) const {
  std::array<double, kNumJoints> gaps{};
  for (int k = 0; k < kNumJoints; ++k) gaps[k] = gap(state, k);
  const std::array<bool, kNumJoints> active = activeLinks(gaps);
  double V = 0.0;
  for (int k = 0; k < kNumJoints; ++k)
    if (active[k]) V += huntCrossleyPotential(sphere_, -gaps[k]);
  return V;
}

Vec7 ObstacleContact::jointTorques(const SimTK::State& state, const ContactSnapshot& snap) const {
  const SimTK::SimbodyMatterSubsystem& matter = plant_.matter();
  SimTK::Vector_<SimTK::SpatialVec> F(matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  for (int k = 0; k < kNumJoints; ++k) {
    const LinkContact& lc = snap.links[k];
    if (!lc.active) continue;
    const SimTK::MobilizedBody& body = plant_.link(k);
    body.applyForceToBodyPoint(state, body.findStationAtGroundPoint(state, toSimTK(lc.point_m)), toSimTK(lc.force_N), F);
  }
  SimTK::Vector tau;
  matter.multiplyBySystemJacobianTranspose(state, F, tau);
  return plant_.jointEntries(tau);
}

}  // namespace lwr

namespace lwr {

// D = |closest axis point - centre| and its first two time derivatives, from
// the capsule's end points a, b (material points of the link): for a closest
// point inside the segment D² = |w|² - (w·e)² with w = c - a, e = (b - a)/L
// (L constant); at an end point p, D² = |p - c|². Then D = √S,
// Ḋ = Ṡ/(2D), D̈ = (S̈ - 2Ḋ²)/(2D) with S = D².
ObstacleContact::NormalMotion ObstacleContact::normalMotion(const SimTK::State& state, int k, bool acceleration) const {
  const SimTK::MobilizedBody& body = plant_.link(k);
  const CollisionCapsule& cap = capsules_[k];
  const SimTK::Vec3 p0(cap.p0_m.x(), cap.p0_m.y(), cap.p0_m.z()), p1(cap.p1_m.x(), cap.p1_m.y(), cap.p1_m.z());
  const Vec3 a = toEigen(body.findStationLocationInGround(state, p0));
  const Vec3 b = toEigen(body.findStationLocationInGround(state, p1));
  const Vec3 va = toEigen(body.findStationVelocityInGround(state, p0));
  const Vec3 vb = toEigen(body.findStationVelocityInGround(state, p1));
  Vec3 aa = Vec3::Zero(), ab = Vec3::Zero();
  if (acceleration) {
    aa = toEigen(body.findStationAccelerationInGround(state, p0));
    ab = toEigen(body.findStationAccelerationInGround(state, p1));
  }
  const Vec3 ab_vec = b - a;
  const double len2 = ab_vec.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((sphere_.center - a).dot(ab_vec) / len2, 0.0, 1.0) : 0.0;
  double S, Sd, Sdd;
  if (s > 0.0 && s < 1.0) {
    const double L = std::sqrt(len2);
    const Vec3 w = sphere_.center - a, wd = -va, wdd = -aa;
    const Vec3 e = ab_vec / L, ed = (vb - va) / L, edd = (ab - aa) / L;
    const double P = w.dot(e), Pd = wd.dot(e) + w.dot(ed), Pdd = wdd.dot(e) + 2.0 * wd.dot(ed) + w.dot(edd);
    S = w.squaredNorm() - P * P;
    Sd = 2.0 * w.dot(wd) - 2.0 * P * Pd;
    Sdd = 2.0 * (wd.squaredNorm() + w.dot(wdd)) - 2.0 * (Pd * Pd + P * Pdd);
  } else {
    const bool at_b = s >= 1.0;
    const Vec3 w = (at_b ? b : a) - sphere_.center, wd = at_b ? vb : va, wdd = at_b ? ab : aa;
    S = w.squaredNorm();
    Sd = 2.0 * w.dot(wd);
    Sdd = 2.0 * (wd.squaredNorm() + w.dot(wdd));
  }
  const double D = std::sqrt(std::max(S, 0.0));
  const double Dd = D > 0.0 ? Sd / (2.0 * D) : 0.0;
  const double Ddd = D > 0.0 ? (Sdd - 2.0 * Dd * Dd) / (2.0 * D) : 0.0;
  NormalMotion m;
  m.depth_m = sphere_.radius + cap.radius_m - D;
  m.rate_m_per_s = -Dd;
  m.accel_m_per_s2 = acceleration ? -Ddd : 0.0;
  return m;
}

}  // namespace lwr
