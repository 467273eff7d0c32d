// lwr-scene-search: a scripted search for the paper's scene (design.md sec. 6,
// issue 6): where to put the sphere so that, in test 1, the first impacts fall
// on link 4 between 0.25 and 0.5 s, "about halfway along and above the path,
// close to the elbow". Candidates are placed on the forearm's path in the
// obstacle-free run: at time t* and distance s from the elbow along link 4's
// axis, moved ahead along that point's velocity (and up) so the link meets
// the sphere there. Each candidate runs tests 1 and 2; the table is sorted by
// how well test 1 matches (link 4 first, time window), then by |F_peak − 55 N|.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "analysis/metrics.h"
#include "contact/sphere_capsule.h"
#include "experiments/runner.h"
#include "experiments/simulator.h"
#include "model/kinematics.h"

namespace {

struct Candidate {
  lwr::Vec3 center;
  double t_star, s_m, lift_m;
  double first_contact = NAN, peak1 = NAN, peak2 = NAN, pos_err1 = NAN;
  int first_link = 0, impacts = 0;
  bool link4_only_first = false;
  std::string links;
};

double metric(const lwr::RunResult& r, const char* name) { return lwr::metricValue(r.metrics, name); }

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  lwr::Scenario base;
  const lwr::LwrParameters params = lwr::loadScenarioModel(base);
  const lwr::Model model = lwr::buildModel(params);
  lwr::Scenario free = base;
  free.obstacle_enabled = false;
  free.strategy = "none";
  const lwr::RunResult nominal = lwr::simulateRun(free, params, params);

  std::vector<Candidate> cands;
  const std::vector<double> times = quick ? std::vector<double>{0.30, 0.36} : std::vector<double>{0.28, 0.31, 0.34, 0.37, 0.40, 0.43};
  const std::vector<double> dists = quick ? std::vector<double>{0.12} : std::vector<double>{0.06, 0.10, 0.14, 0.18};
  const std::vector<double> lifts = quick ? std::vector<double>{0.0} : std::vector<double>{-0.02, 0.0, 0.02};
  lwr::Data d;
  for (double t : times)
    for (double s : dists)
      for (double lift : lifts) {
        const std::size_t k = static_cast<std::size_t>(std::lround(t / base.controlPeriod()));
        auto point = [&](std::size_t i) {
          lwr::forwardKinematics(model, d, nominal.q[i]);
          const lwr::Pose link4 = lwr::linkPose(model, d, 3);
          return lwr::Vec3(link4.p + link4.R * lwr::Vec3(0, 0, s));
        };
        const lwr::Vec3 p = point(k), v = (point(k + 1) - point(k - 1)) / (2 * base.controlPeriod());
        // Skip spheres that would already overlap the arm at rest at t = 0.
        lwr::forwardKinematics(model, d, nominal.q[0]);
        Candidate c;
        c.t_star = t;
        c.s_m = s;
        c.lift_m = lift;
        // Ahead of the link by the two radii (just touching at t*), and up.
        c.center = p + v.normalized() * (base.obstacle_radius_m + 0.07) + lwr::Vec3(0, 0, lift);
        bool overlaps = false;
        for (int j = 0; j < lwr::kNumJoints; ++j) {
          const lwr::Pose X = lwr::linkPose(model, d, j);
          const lwr::CollisionCapsule& cap = params.capsules[j];
          const lwr::SphereObstacle sphere{c.center, base.obstacle_radius_m, 1.0, 1.0, 0.0};
          overlaps |= lwr::sphereCapsuleGeometry(sphere, X.p + X.R * cap.p0_m, X.p + X.R * cap.p1_m, cap.radius_m).gap_m < 0.0;
        }
        if (!overlaps) cands.push_back(c);
      }

  std::fprintf(stderr, "lwr-scene-search: %zu candidates, 2 runs each\n", cands.size());
  for (Candidate& c : cands) {
    std::vector<lwr::Scenario> tests = lwr::paperTests(base);
    for (lwr::Scenario& sc : tests) sc.obstacle_center_m = c.center;
    const lwr::RunResult t1 = lwr::runScenario(tests[0]);
    const lwr::RunResult t2 = lwr::runScenario(tests[1]);
    c.first_contact = metric(t1, "first_contact_s");
    c.peak1 = metric(t1, "peak_contact_force_N");
    c.peak2 = metric(t2, "peak_contact_force_N");
    c.pos_err1 = metric(t1, "max_position_error_m");
    c.impacts = static_cast<int>(metric(t1, "num_impacts"));
    c.links = lwr::linksHitString(t1);
    // Which links touch at the first contact tick.
    for (std::size_t k = 0; k < t1.numTicks(); ++k) {
      if (t1.penetration[k].maxCoeff() <= 0.0) continue;
      c.link4_only_first = t1.penetration[k][3] > 0.0 && (t1.penetration[k].array() > 0.0).count() == 1;
      t1.penetration[k].maxCoeff(&c.first_link);
      ++c.first_link;
      break;
    }
  }
  auto good = [](const Candidate& c) {
    return c.link4_only_first && c.first_contact >= 0.25 && c.first_contact <= 0.5;
  };
  std::sort(cands.begin(), cands.end(), [&](const Candidate& a, const Candidate& b) {
    if (good(a) != good(b)) return good(a);
    return std::abs(a.peak1 - 55.0) < std::abs(b.peak1 - 55.0);
  });
  std::printf("%-26s %5s %5s %6s %8s %6s %7s %8s %8s %6s %9s\n", "centre (m)", "t*", "s", "lift", "contact", "first",
              "links", "F1/N", "F2/N", "F2/F1", "e1/mm");
  for (const Candidate& c : cands)
    std::printf("%7.3f,%7.3f,%7.3f    %5.2f %5.2f %6.2f %8.3f %6s %7s %8.1f %8.1f %6.2f %9.2f\n", c.center.x(),
                c.center.y(), c.center.z(), c.t_star, c.s_m, c.lift_m, c.first_contact,
                c.link4_only_first ? "4" : std::to_string(c.first_link).c_str(), c.links.c_str(), c.peak1, c.peak2,
                c.peak2 / c.peak1, 1e3 * c.pos_err1);
  if (!cands.empty() && good(cands.front()))
    std::printf("\nbest: --obstacle.center %.4f,%.4f,%.4f\n", cands.front().center.x(), cands.front().center.y(),
                cands.front().center.z());
  return 0;
}
