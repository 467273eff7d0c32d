#include "experiments/sim/iso15066_run.h"

#include <cmath>

#include "model/crba.h"
#include "model/jacobian.h"
#include "model/kinematics.h"

namespace lwr {
namespace {

// m_u at the first row of `link`'s contact with a force; NaN without one.
double effectiveMassAtContact(const LwrParameters& p, const RunResult& run, int link) {
  const std::size_t l = static_cast<std::size_t>(link);
  for (std::size_t k = 0; k < run.contact_force.size() && k < run.q.size(); ++k) {
    const Vec3 F = run.contact_force[k][l];
    if (F.squaredNorm() == 0.0) continue;
    const Model model = buildModel(p);
    Data d;
    forwardKinematics(model, d, run.q[k]);
    const Vec3 n = -F.normalized();  // the arm pushes against the force it feels
    const Vec7 Jn = linkPointJacobian(d, link, run.contact_point[k][l]).transpose() * n;
    const Mat7 M = crba(model, d, run.q[k]);
    return 1.0 / Jn.dot(M.ldlt().solve(Jn));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

Iso15066Context iso15066Context(const Scenario& sc, const LwrParameters& p, const RunResult& run,
                                const MetricList& metrics) {
  Iso15066Context ctx;
  for (int i = 0; i < kMaxObstacles; ++i) {
    const ObstacleConfig& o = sc.obstacleAt(i);
    if (!o.enabled) continue;
    ++ctx.num_obstacles;
    Iso15066Obstacle& r = ctx.obstacles[static_cast<std::size_t>(i)];
    r.region = findBodyRegion(o.region);
    if (!r.region) continue;
    const bool own_law = o.region_support == "rigid";  // else the region's spring (contact/obstacle_contact.h)
    r.stiffness = own_law ? o.stiffness : r.region->stiffness_N_per_m;
    r.exponent = own_law ? o.exponent : 1.0;
    r.radius_m = o.shape == "sphere" || o.shape == "capsule" ? o.radius : 0.0;
  }
  for (int k = 0; k < kNumJoints; ++k) {
    ctx.link_radius_m[static_cast<std::size_t>(k)] = p.capsules[static_cast<std::size_t>(k)].radius_m;
    ctx.robot_mass_kg += p.links[static_cast<std::size_t>(k)].mass_kg;
  }
  const double link = metricValue(metrics, "peak_contact_link");
  if (!std::isnan(link)) ctx.effective_mass_kg = effectiveMassAtContact(p, run, static_cast<int>(link) - 1);
  return ctx;
}

}  // namespace lwr
