// The body regions of ObstacleContact (contact/obstacle_contact.h): the point
// masses of free and anchored regions, their anchors, and every obstacle's
// kinematics (its motion's or its body's).
#include <stdexcept>

#include "contact/obstacle_contact.h"
#include "model/iso15066_regions.h"

namespace lwr {
namespace {

SimTK::Vec3 toSimTK(const Vec3& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

Vec3 threeQ(const SimTK::MobilizedBody& b, const SimTK::State& s) {
  return Vec3(b.getOneQ(s, 0), b.getOneQ(s, 1), b.getOneQ(s, 2));
}
Vec3 threeU(const SimTK::MobilizedBody& b, const SimTK::State& s) {
  return Vec3(b.getOneU(s, 0), b.getOneU(s, 1), b.getOneU(s, 2));
}

}  // namespace

void ObstacleContact::addRegionBodies(SimbodyPlant& plant) {
  damped_ = false;
  for (int i = 0; i < kMaxObstacles; ++i) {
    ObstacleConfig& c = configs_[static_cast<std::size_t>(i)];
    if (!c.enabled) continue;
    const BodyRegion* region = findBodyRegion(c.region);
    if (region && c.region_support != "rigid") {
      // ISO/TS 15066's two-body model: a linear, undamped contact spring k_H (Table A.3).
      c.stiffness = region->stiffness_N_per_m;
      c.exponent = 1.0;
      c.damping = 0.0;
      if (c.region_support == "free" || c.region_support == "anchored")
        body_[static_cast<std::size_t>(i)] = plant.addPointMass(region->mass_kg, c.center);
    } else if (!region && c.region_support != "rigid") {
      throw std::invalid_argument("obstacle.region_support " + c.region_support + " needs a body region");
    }
    damped_ = damped_ || c.damping != 0.0;
  }
}

const SimTK::MobilizedBody& ObstacleContact::body(int i) const {
  return plant_.matter().getMobilizedBody(body_[static_cast<std::size_t>(i)]);
}

void ObstacleContact::setInitialState(SimTK::State& state) const {
  for (int i = 0; i < kMaxObstacles; ++i) {
    if (!present(i) || !hasBody(i)) continue;
    const ObstacleConfig& c = configs_[static_cast<std::size_t>(i)];
    const ObstacleKinematics set = motion_[static_cast<std::size_t>(i)].at(0.0);
    const Vec3 v = c.region_support == "free" ? c.velocity : set.velocity_m_per_s;
    for (int d = 0; d < 3; ++d) {
      body(i).setOneQ(state, d, set.offset_m[d]);
      body(i).setOneU(state, d, v[d]);
    }
  }
}

ObstacleKinematics ObstacleContact::kinematics(const SimTK::State& state, int i, bool acceleration) const {
  if (!hasBody(i)) return motion_[static_cast<std::size_t>(i)].at(state.getTime());
  const SimTK::MobilizedBody& b = body(i);
  ObstacleKinematics k;
  k.offset_m = threeQ(b, state);
  k.velocity_m_per_s = threeU(b, state);
  if (acceleration) k.acceleration_m_per_s2 = Vec3(b.getOneUDot(state, 0), b.getOneUDot(state, 1), b.getOneUDot(state, 2));
  return k;
}

// F = k_a (x_s - x) + c_a (v_s - v) on the anchored body, x_s its set-point
// (the obstacle's motion).
void ObstacleContact::addAnchorForces(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
  for (int i = 0; i < kMaxObstacles; ++i) {
    const ObstacleConfig& c = configs_[static_cast<std::size_t>(i)];
    if (!present(i) || !hasBody(i) || c.region_support != "anchored") continue;
    const ObstacleKinematics set = motion_[static_cast<std::size_t>(i)].at(state.getTime());
    const ObstacleKinematics now = kinematics(state, i);
    const Vec3 F = c.region_anchor_stiffness * (set.offset_m - now.offset_m) +
                   c.region_anchor_damping * (set.velocity_m_per_s - now.velocity_m_per_s);
    body(i).applyForceToBodyPoint(state, SimTK::Vec3(0), toSimTK(F), bodyForces);
  }
}

double ObstacleContact::anchorEnergy(const SimTK::State& state) const {
  double V = 0.0;
  for (int i = 0; i < kMaxObstacles; ++i) {
    const ObstacleConfig& c = configs_[static_cast<std::size_t>(i)];
    if (!present(i) || !hasBody(i) || c.region_support != "anchored") continue;
    const Vec3 stretch = motion_[static_cast<std::size_t>(i)].at(state.getTime()).offset_m - threeQ(body(i), state);
    V += 0.5 * c.region_anchor_stiffness * stretch.squaredNorm();
  }
  return V;
}

}  // namespace lwr
