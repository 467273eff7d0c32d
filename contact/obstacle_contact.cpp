#include "contact/obstacle_contact.h"

#include <algorithm>
#include <cmath>

namespace lwr {
namespace {

Vec3 toEigen(const SimTK::Vec3& v) { return Vec3(v[0], v[1], v[2]); }
SimTK::Vec3 toSimTK(const Vec3& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

std::array<ObstacleConfig, kMaxObstacles> onlyFirst(const ObstacleConfig& c) {
  std::array<ObstacleConfig, kMaxObstacles> all;
  all[0] = c;
  for (std::size_t i = 1; i < all.size(); ++i) all[i].enabled = false;
  return all;
}

}  // namespace

ObstacleContact::ObstacleContact(SimbodyPlant& plant, const LwrParameters& params,
                                 const std::array<ObstacleConfig, kMaxObstacles>& obstacles)
    : plant_(plant), configs_(obstacles), capsules_(params.capsules) {
  first_ = -1;
  for (int i = 0; i < kMaxObstacles; ++i) {
    const ObstacleConfig& c = configs_[static_cast<std::size_t>(i)];
    present_[static_cast<std::size_t>(i)] = c.enabled;
    motion_.emplace_back(c);
    shapes_.push_back(c.enabled ? makeShape(c, Vec3::Zero()) : ObstacleShape{});
    if (!c.enabled) continue;
    if (first_ < 0) first_ = i;
    damped_ = damped_ || c.damping != 0.0;
  }
  if (first_ < 0) first_ = 0;
  addRegionBodies(plant);
}

ObstacleContact::ObstacleContact(SimbodyPlant& plant, const LwrParameters& params, const ObstacleConfig& obstacle)
    : ObstacleContact(plant, params, onlyFirst(obstacle)) {}

ObstacleContact::Segment ObstacleContact::segment(const SimTK::State& state, int k) const {
  const SimTK::MobilizedBody& body = plant_.link(k);
  const CollisionCapsule& c = capsules_[static_cast<std::size_t>(k)];
  return {toEigen(body.findStationLocationInGround(state, toSimTK(c.p0_m))),
          toEigen(body.findStationLocationInGround(state, toSimTK(c.p1_m)))};
}

ObstacleContact::Segments ObstacleContact::segments(const SimTK::State& state) const {
  Segments seg;
  for (int k = 0; k < kNumJoints; ++k) seg[static_cast<std::size_t>(k)] = segment(state, k);
  return seg;
}

ObstacleShape ObstacleContact::shapeAt(int i, const SimTK::State& state) const {
  const std::size_t ii = static_cast<std::size_t>(i);
  if (!moves(i)) return shapes_[ii];
  ObstacleShape s = shapes_[ii];
  s.center = configs_[ii].center + kinematics(state, i).offset_m;
  return s;
}

ObstacleContact::Contacts ObstacleContact::contacts(int i, const SimTK::State& state, const Segments& seg) const {
  const ObstacleShape shape = shapeAt(i, state);
  Contacts c;
  std::array<Vec3, kNumJoints> a, b;
  std::array<double, kNumJoints> r{};
  for (std::size_t k = 0; k < kNumJoints; ++k) {
    a[k] = seg[k].a, b[k] = seg[k].b, r[k] = capsules_[k].radius_m;
    c.geo[k] = shapeCapsuleGeometry(shape, a[k], b[k], r[k]);
  }
  c.active = actingLinks(c.geo, a, b, r);
  return c;
}

double ObstacleContact::gap(const SimTK::State& state, int k) const {
  const Segment seg = segment(state, k);  // this link's only: the event witnesses ask link by link
  const double r = capsules_[static_cast<std::size_t>(k)].radius_m;
  double g = 0.0;
  bool any = false;
  for (int i = 0; i < kMaxObstacles; ++i) {
    if (!present(i)) continue;
    const double gi = shapeCapsuleGeometry(shapeAt(i, state), seg.a, seg.b, r).gap_m;
    g = any ? std::min(g, gi) : gi;
    any = true;
  }
  return g;
}

void ObstacleContact::evaluateObstacle(const SimTK::State& state, int i, const Segments& seg,
                                       ObstacleRecord& rec) const {
  const ObstacleConfig& config = configs_[static_cast<std::size_t>(i)];
  const bool moving = moves(i);
  const ObstacleKinematics kin = kinematics(state, i);
  rec.present = true;
  rec.position_m = moving ? Vec3(config.center + kin.offset_m) : config.center;
  rec.velocity_m_per_s = kin.velocity_m_per_s;
  const Contacts c = contacts(i, state, seg);
  double strongest = 0.0;
  for (int k = 0; k < kNumJoints; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    LinkContact& lc = rec.links[kk];
    lc.gap_m = c.geo[kk].gap_m;
    if (!c.active[kk]) continue;
    const SimTK::MobilizedBody& body = plant_.link(k);
    const SimTK::Vec3 station = body.findStationAtGroundPoint(state, toSimTK(c.geo[kk].point_m));
    lc.active = true;
    lc.penetration_m = -lc.gap_m;
    lc.point_m = c.geo[kk].point_m;
    lc.point_velocity_m_per_s = toEigen(body.findStationVelocityInGround(state, station));
    // δ = -gap: the material point at the contact point moves along the
    // normal like the axis point; the obstacle's surface with its velocity.
    lc.penetration_rate_m_per_s = moving ? -c.geo[kk].normal.dot(lc.point_velocity_m_per_s - kin.velocity_m_per_s)
                                                  : -c.geo[kk].normal.dot(lc.point_velocity_m_per_s);
    lc.normal_force_N = huntCrossleyForce(config, lc.penetration_m, lc.penetration_rate_m_per_s);
    lc.force_N = lc.normal_force_N * c.geo[kk].normal;
    rec.force_N += lc.force_N;
    if (lc.normal_force_N > strongest) {
      strongest = lc.normal_force_N;
      rec.strongest_link = k;
      rec.point_m = lc.point_m;
    }
  }
}

void ObstacleContact::combine(ContactSnapshot& snap) {
  for (std::size_t k = 0; k < kNumJoints; ++k) {
    LinkContact& out = snap.links[k];
    bool any = false, touched = false;
    double hardest = 0.0;
    for (const ObstacleRecord& rec : snap.obstacles) {
      if (!rec.present) continue;
      const LinkContact& lc = rec.links[k];
      if (!any) {
        out = lc;  // one obstacle: its values, bit for bit
      } else {
        out.gap_m = std::min(out.gap_m, lc.gap_m);
        if (lc.active && !touched) {
          const double gap = out.gap_m;
          out = lc;
          out.gap_m = gap;
        } else if (lc.active) {
          out.penetration_m = std::max(out.penetration_m, lc.penetration_m);
          out.force_N += lc.force_N;
          if (lc.normal_force_N > hardest) {  // the hardest push gives point and rate
            hardest = lc.normal_force_N;
            out.point_m = lc.point_m;
            out.penetration_rate_m_per_s = lc.penetration_rate_m_per_s;
            out.point_velocity_m_per_s = lc.point_velocity_m_per_s;
          }
          out.normal_force_N += lc.normal_force_N;
        }
      }
      if (lc.active && !touched) hardest = lc.normal_force_N;
      any = true;
      touched = touched || lc.active;
    }
  }
  double strongest = 0.0;
  for (int k = 0; k < kNumJoints; ++k) {
    const LinkContact& lc = snap.links[static_cast<std::size_t>(k)];
    if (!lc.active) continue;
    snap.total_force_N += lc.force_N;
    if (lc.normal_force_N > strongest) {
      strongest = lc.normal_force_N;
      snap.strongest_link = k;
    }
  }
}

ContactSnapshot ObstacleContact::evaluate(const SimTK::State& state) const {
  const Segments seg = segments(state);
  ContactSnapshot snap;
  for (int i = 0; i < kMaxObstacles; ++i)
    if (present(i)) evaluateObstacle(state, i, seg, snap.obstacles[static_cast<std::size_t>(i)]);
  combine(snap);
  return snap;
}

void ObstacleContact::addBodyForces(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
  const ContactSnapshot snap = evaluate(state);
  for (const ObstacleRecord& rec : snap.obstacles) {
    for (int k = 0; rec.present && k < kNumJoints; ++k) {
      const LinkContact& lc = rec.links[static_cast<std::size_t>(k)];
      if (!lc.active || lc.normal_force_N == 0.0) continue;
      const SimTK::MobilizedBody& body = plant_.link(k);
      const SimTK::Vec3 station = body.findStationAtGroundPoint(state, toSimTK(lc.point_m));
      body.applyForceToBodyPoint(state, station, toSimTK(lc.force_N), bodyForces);
      // Newton's third law on the region's point mass (at its centre: it cannot turn).
      const int i = static_cast<int>(&rec - snap.obstacles.data());
      if (hasBody(i)) this->body(i).applyForceToBodyPoint(state, SimTK::Vec3(0), toSimTK(-lc.force_N), bodyForces);
    }
  }
  addAnchorForces(state, bodyForces);
}

double ObstacleContact::potentialEnergy(const SimTK::State& state) const {
  const Segments seg = segments(state);
  double V = 0.0;
  for (int i = 0; i < kMaxObstacles; ++i) {
    if (!present(i)) continue;
    const Contacts c = contacts(i, state, seg);
    for (std::size_t k = 0; k < kNumJoints; ++k)
      if (c.active[k]) V += huntCrossleyPotential(configs_[static_cast<std::size_t>(i)], -c.geo[k].gap_m);
  }
  return V + anchorEnergy(state);
}

Vec7 ObstacleContact::jointTorques(const SimTK::State& state, const ContactSnapshot& snap) const {
  const SimTK::SimbodyMatterSubsystem& matter = plant_.matter();
  SimTK::Vector_<SimTK::SpatialVec> F(matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  for (const ObstacleRecord& rec : snap.obstacles) {
    for (int k = 0; rec.present && k < kNumJoints; ++k) {
      const LinkContact& lc = rec.links[static_cast<std::size_t>(k)];
      if (!lc.active) continue;
      const SimTK::MobilizedBody& body = plant_.link(k);
      body.applyForceToBodyPoint(state, body.findStationAtGroundPoint(state, toSimTK(lc.point_m)),
                                 toSimTK(lc.force_N), F);
    }
  }
  SimTK::Vector tau;
  matter.multiplyBySystemJacobianTranspose(state, F, tau);
  return plant_.jointEntries(tau);
}

}  // namespace lwr
