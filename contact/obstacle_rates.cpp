// ObstacleContact::normalMotion (contact/obstacle_contact.h): the penetration
// of one link into one obstacle and its first two time derivatives.
#include <algorithm>
#include <cmath>

#include "contact/obstacle_contact.h"

namespace lwr {
namespace {

Vec3 toEigen(const SimTK::Vec3& v) { return Vec3(v[0], v[1], v[2]); }

struct EndMotion {
  Vec3 a, b, va, vb, aa, ab;
};

// D = |closest axis point - centre| and its first two time derivatives, from
// the capsule's end points a, b (material points of the link) and the centre
// c (moving with ċ, c̈): for a closest point inside the segment
// D² = |w|² - (w·e)² with w = c - a, e = (b - a)/L (L constant); at an end
// point p, D² = |p - c|². Then D = √S, Ḋ = Ṡ/(2D), D̈ = (S̈ - 2Ḋ²)/(2D) with S = D².
void sphereDistance(const EndMotion& m, const Vec3& c, const ObstacleKinematics* moving, double& D, double& Dd,
                    double& Ddd) {
  const Vec3 ab_vec = m.b - m.a;
  const double len2 = ab_vec.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((c - m.a).dot(ab_vec) / len2, 0.0, 1.0) : 0.0;
  const Vec3 vc = moving ? moving->velocity_m_per_s : Vec3::Zero();
  const Vec3 ac = moving ? moving->acceleration_m_per_s2 : Vec3::Zero();
  double S, Sd, Sdd;
  if (s > 0.0 && s < 1.0) {
    const double L = std::sqrt(len2);
    const Vec3 w = c - m.a;
    const Vec3 wd = moving ? Vec3(vc - m.va) : Vec3(-m.va), wdd = moving ? Vec3(ac - m.aa) : Vec3(-m.aa);
    const Vec3 e = ab_vec / L, ed = (m.vb - m.va) / L, edd = (m.ab - m.aa) / L;
    const double P = w.dot(e), Pd = wd.dot(e) + w.dot(ed), Pdd = wdd.dot(e) + 2.0 * wd.dot(ed) + w.dot(edd);
    S = w.squaredNorm() - P * P;
    Sd = 2.0 * w.dot(wd) - 2.0 * P * Pd;
    Sdd = 2.0 * (wd.squaredNorm() + w.dot(wdd)) - 2.0 * (Pd * Pd + P * Pdd);
  } else {
    const bool at_b = s >= 1.0;
    const Vec3 w = (at_b ? m.b : m.a) - c;
    const Vec3 vp = at_b ? m.vb : m.va, ap = at_b ? m.ab : m.aa;
    const Vec3 wd = moving ? Vec3(vp - vc) : vp, wdd = moving ? Vec3(ap - ac) : ap;
    S = w.squaredNorm();
    Sd = 2.0 * w.dot(wd);
    Sdd = 2.0 * (wd.squaredNorm() + w.dot(wdd));
  }
  D = std::sqrt(std::max(S, 0.0));
  Dd = D > 0.0 ? Sd / (2.0 * D) : 0.0;
  Ddd = D > 0.0 ? (Sdd - 2.0 * Dd * Dd) / (2.0 * D) : 0.0;
}

}  // namespace

ObstacleContact::NormalMotion ObstacleContact::normalMotion(const SimTK::State& state, int i, int k,
                                                            bool acceleration) const {
  const SimTK::MobilizedBody& body = plant_.link(k);
  const CollisionCapsule& cap = capsules_[static_cast<std::size_t>(k)];
  const SimTK::Vec3 p0(cap.p0_m.x(), cap.p0_m.y(), cap.p0_m.z()), p1(cap.p1_m.x(), cap.p1_m.y(), cap.p1_m.z());
  EndMotion m{toEigen(body.findStationLocationInGround(state, p0)), toEigen(body.findStationLocationInGround(state, p1)),
              toEigen(body.findStationVelocityInGround(state, p0)), toEigen(body.findStationVelocityInGround(state, p1)),
              Vec3::Zero(), Vec3::Zero()};
  if (acceleration) {
    m.aa = toEigen(body.findStationAccelerationInGround(state, p0));
    m.ab = toEigen(body.findStationAccelerationInGround(state, p1));
  }
  const ObstacleConfig& config = configs_[static_cast<std::size_t>(i)];
  const ObstacleKinematics kin = kinematics(state, i, acceleration);
  NormalMotion out;
  const ObstacleShape shape = shapeAt(i, state);
  if (shape.kind == ShapeKind::Sphere) {
    double D = 0.0, Dd = 0.0, Ddd = 0.0;
    sphereDistance(m, shape.center, moves(i) ? &kin : nullptr, D, Dd, Ddd);
    out.depth_m = config.radius + cap.radius_m - D;
    out.rate_m_per_s = -Dd;
    out.accel_m_per_s2 = acceleration ? -Ddd : 0.0;
    return out;
  }
  // The other shapes: the axis point's motion along the normal (the closest
  // point slides along the segment, which does not change the distance to first order).
  const CapsuleGeometry g = shapeCapsuleGeometry(shape, m.a, m.b, cap.radius_m);
  const double len2 = (m.b - m.a).squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((g.axis_point_m - m.a).dot(m.b - m.a) / len2, 0.0, 1.0) : 0.0;
  const Vec3 v = (1.0 - s) * m.va + s * m.vb - kin.velocity_m_per_s;
  const Vec3 a = (1.0 - s) * m.aa + s * m.ab - kin.acceleration_m_per_s2;
  out.depth_m = -g.gap_m;
  out.rate_m_per_s = -g.normal.dot(v);
  out.accel_m_per_s2 = acceleration ? -g.normal.dot(a) : 0.0;
  return out;
}

}  // namespace lwr
