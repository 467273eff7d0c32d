// lwr-scene-search --search: a scripted search for the paper's scene: where to put the sphere so that, in test 1, the first impacts fall
// on link 4 between 0.25 and 0.5 s, "about halfway along and above the path,
// close to the elbow". Candidates are placed on the forearm's path in the
// obstacle-free run: at time t* and distance s from the elbow along link 4's
// axis, moved ahead along that point's velocity (and up) so the link meets
// the sphere there. Each candidate runs the paper's three tests and scores one
// point per trend of the paper it shows (test 1: link 4 first in 0.25-0.5 s,
// completed; test 2: force ≤ 0.8×, position error ≤ 0.6×, orientation ≥ 3×
// and recovered; test 3: abort and rest) plus one for the placement (above
// the path, near its middle); the table is sorted by score, then by whether
// relaxation cuts the force, then by |F_peak − 55 N|.
// --poses also varies the start pose (27 IK start configurations); --quick
// runs a handful of candidates (a smoke test). The placement is
// experiments/sim/scene_placement.h's.
#include <algorithm>
#include <atomic>
#include <thread>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "apps/scene_search_trends.h"
#include "experiments/scenario/option_error.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/scene_placement.h"
#include "experiments/sim/simulator.h"
#include "experiments/sim/inverse_kinematics.h"
#include "model/kinematics.h"

namespace {

struct Candidate {
  int pose = 0;
  lwr::Vec7 q0;
  lwr::Vec3 center;
  double t_star, s_m, lift_m;
  double first_contact = NAN, peak1 = NAN, peak2 = NAN, pos_err1 = NAN, speed1 = NAN;
  // Largest |q - mid| / half-range and |q̇| / q̇_max over the three tests and
  // joints (a real LWR4 needs the first <= kMaxPositionRatio).
  double position_ratio = NAN, speed_ratio = NAN;
  int score = 0;  // how many of the paper's trends this scene shows, 0..7
  int first_link = 0, impacts = 0;
  bool link4_only_first = false;
  std::string links;
};

// Every joint within 95 % of its range in all three tests: a scene a real
// LWR4 can make without touching its end stops.
constexpr double kMaxPositionRatio = 0.95;

double metric(const lwr::RunResult& r, const char* name) { return lwr::metricValue(r.metrics, name); }

// The grids of the search: --quick a handful, --poses fewer per pose.
struct SearchGrid {
  std::vector<double> times, dists, lifts;
};

SearchGrid searchGrid(bool quick, bool poses) {
  if (quick) return {{0.30, 0.36}, {0.12}, {0.0}};
  if (poses) return {{0.30, 0.36, 0.42}, {0.10, 0.16}, {0.0, 0.05}};
  return {{0.28, 0.31, 0.34, 0.37, 0.40, 0.43}, {0.06, 0.10, 0.14, 0.18}, {-0.02, 0.0, 0.02}};
}

// Start poses: the default, and (--poses) the flange at other start points
// with the tool down, turned about the vertical by a yaw, and the elbow swung
// by the IK seed's joint 3. The yaw matters for joint 7: along the line it
// turns with joint 1 (about 1.5 rad on the default path), so a start near one
// end of its range runs it past its limit.
std::vector<lwr::Vec7> startPoses(const lwr::Scenario& base, const lwr::LwrParameters& params,
                                  const lwr::Model& model, bool poses) {
  std::vector<lwr::Vec7> starts{base.trajectory.q_initial};
  if (!poses) return starts;
  lwr::Mat3 down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  for (double yaw : {0.0, M_PI / 2, M_PI})
    for (double x0 : {0.45, 0.55, 0.65})
      for (double z0 : {0.25, 0.35, 0.45})
        for (double q3 : {-0.8, 0.0, 0.8}) {
          lwr::Vec7 seed;
          seed << -0.3, -0.4, q3, 1.6, 0.0, -0.9, -yaw;
          const lwr::Mat3 R = Eigen::AngleAxisd(yaw, lwr::Vec3::UnitZ()).toRotationMatrix() * down;
          const lwr::IkResult ik = lwr::solveFlangePose(model, lwr::Vec3(x0, -0.445, z0), R, seed, 500, 1e-9);
          // The line starts at FK(q0) anyway: a millimetre off the target point is fine.
          const bool in_limits = (ik.q.array() > params.q_min_rad.array()).all() &&
                                 (ik.q.array() < params.q_max_rad.array()).all();
          if (ik.position_error_m < 1e-3 && ik.orientation_error_rad < 1e-2 && in_limits) starts.push_back(ik.q);
        }
  return starts;
}

// The candidates of one start pose: spheres on the forearm's path in the
// obstacle-free run (experiments/sim/scene_placement.h), none overlapping the
// arm at rest at t = 0.
void addCandidates(const lwr::Scenario& base, const lwr::LwrParameters& params, const SearchGrid& grid, int pose,
                   std::vector<Candidate>& cands) {
  const lwr::RunResult nominal = lwr::simulateRun(lwr::obstacleFreeScenario(base), params, params);
  if (!nominal.status.ok()) return;
  // A pose whose free motion already leaves 95 % of a joint's range (|q - mid|
  // / half-range) or the path by 1 cm cannot give a feasible scene: skip it.
  if (lwr::maxJointRangeRatio(nominal, params) > kMaxPositionRatio) return;
  for (const lwr::Vec3& e : nominal.e_pos)
    if (e.norm() > 1e-2) return;
  for (double t : grid.times)
    for (double s : grid.dists)
      for (double lift : grid.lifts) {
        lwr::SceneTarget target;
        target.link = 4;
        target.time_s = t;
        target.distance_m = s;
        target.lift_m = lift;
        target.across_axis = false;  // the placement the default scene was chosen with
        Candidate c;
        try {
          c.center = lwr::placeObstacle(base, params, nominal, target).center;
        } catch (const lwr::OptionError&) {  // overlapping the arm at t = 0
          continue;
        }
        c.pose = pose;
        c.q0 = base.trajectory.q_initial;
        c.t_star = t;
        c.s_m = s;
        c.lift_m = lift;
        cands.push_back(c);
      }
}

// Runs the paper's three tests with the candidate's sphere and start pose
// and scores the paper's trends, one point each; placement (above the path,
// within 0.25 m of its middle) one more.
void evaluate(const lwr::Scenario& base, Candidate& c) {
  std::vector<lwr::Scenario> tests = lwr::paperTests(base);
  for (lwr::Scenario& sc : tests) {
    sc.obstacle.center = c.center;
    sc.trajectory.q_initial = c.q0;
  }
  std::vector<lwr::RunResult> runs;
  try {
    for (const lwr::Scenario& sc : tests) runs.push_back(lwr::runScenario(sc));
  } catch (const lwr::InputError&) {  // the start checks refuse it (docs/design.md sec. 12)
    c.score = -1;
    c.links = "refused";
    return;
  }
  const lwr::RunResult &t1 = runs[0], &t2 = runs[1], &t3 = runs[2];
  c.first_contact = metric(t1, "first_contact_s");
  c.peak1 = metric(t1, "peak_contact_force_N");
  c.peak2 = metric(t2, "peak_contact_force_N");
  c.pos_err1 = metric(t1, "max_position_error_m");
  c.speed1 = metric(t1, "impact_speed_m_per_s");
  c.impacts = static_cast<int>(metric(t1, "num_impacts"));
  c.links = lwr::linksHitString(t1);
  c.position_ratio = c.speed_ratio = 0.0;
  for (const lwr::RunResult* r : {&t1, &t2, &t3}) {
    // NaN-safe: a run without the metric (failed early) makes the scene infeasible.
    const double pr = metric(*r, "max_joint_position_ratio"), sr = metric(*r, "max_joint_speed_ratio");
    c.position_ratio = std::isnan(pr) ? INFINITY : std::max(c.position_ratio, pr);
    c.speed_ratio = std::isnan(sr) ? INFINITY : std::max(c.speed_ratio, sr);
  }
  const double deg = M_PI / 180;
  c.score = (metric(t1, "task_completed") == 1.0) + (c.peak2 <= 0.8 * c.peak1) +
            (metric(t2, "max_position_error_m") <= 0.6 * c.pos_err1) +
            (metric(t2, "max_orientation_error_rad") >= 3 * metric(t1, "max_orientation_error_rad") &&
             metric(t2, "final_orientation_error_rad") < deg) +
            (!std::isnan(metric(t3, "abort_time_s")) && metric(t3, "rest_time_s") < tests[2].totalDuration()) +
            (c.center.z() > t1.x.front()[2] + 0.05 &&
             (c.center.head<2>() - 0.5 * (t1.x_d.front().head<2>() + t1.x_d.back().head<2>())).norm() < 0.25);
  // Which links touch at the first contact tick.
  for (std::size_t k = 0; k < t1.numTicks(); ++k) {
    if (t1.penetration[k].maxCoeff() <= 0.0) continue;
    c.link4_only_first = t1.penetration[k][3] > 0.0 && (t1.penetration[k].array() > 0.0).count() == 1;
    t1.penetration[k].maxCoeff(&c.first_link);
    ++c.first_link;
    break;
  }
}

// Candidates are independent runs: two worker threads (one Simbody system each).
void evaluateAll(const lwr::Scenario& base, std::vector<Candidate>& cands) {
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t idx = next++; idx < cands.size(); idx = next++) evaluate(base, cands[idx]);
  };
  std::thread helper(work);
  work();
  helper.join();
}

// Link 4 alone first, between 0.25 and 0.5 s.
bool good(const Candidate& c) { return c.link4_only_first && c.first_contact >= 0.25 && c.first_contact <= 0.5; }

bool feasible(const Candidate& c) { return c.position_ratio <= kMaxPositionRatio; }

// Feasible first, then by score, then link 4 first, then relaxation cutting
// the force (paper), then |F_peak - 55 N|.
void rank(std::vector<Candidate>& cands) {
  for (Candidate& c : cands) c.score += good(c) ? 1 : 0;
  std::sort(cands.begin(), cands.end(), [&](const Candidate& a, const Candidate& b) {
    if (feasible(a) != feasible(b)) return feasible(a);
    if (a.score != b.score) return a.score > b.score;
    if (good(a) != good(b)) return good(a);
    const bool cut_a = a.peak2 < a.peak1, cut_b = b.peak2 < b.peak1;
    if (cut_a != cut_b) return cut_a;
    return std::abs(a.peak1 - 55.0) < std::abs(b.peak1 - 55.0);
  });
}

void printResults(const std::vector<Candidate>& cands, const std::vector<lwr::Vec7>& starts) {
  std::printf("%5s %4s %-26s %5s %5s %6s %8s %6s %7s %8s %7s %8s %6s %9s %6s %6s\n", "score", "pose", "centre (m)", "t*",
              "s", "lift", "contact", "first", "links", "F1/N", "v1", "F2/N", "F2/F1", "e1/mm", "q/lim", "qd/lim");
  for (const Candidate& c : cands)
    std::printf("%5d %4d %7.3f,%7.3f,%7.3f    %5.2f %5.2f %6.2f %8.3f %6s %7s %8.1f %7.2f %8.1f %6.2f %9.2f %6.2f %6.2f\n",
                c.score, c.pose, c.center.x(), c.center.y(), c.center.z(), c.t_star, c.s_m, c.lift_m, c.first_contact,
                c.link4_only_first ? "4" : std::to_string(c.first_link).c_str(), c.links.c_str(), c.peak1, c.speed1,
                c.peak2, c.peak2 / c.peak1, 1e3 * c.pos_err1, c.position_ratio, c.speed_ratio);
  std::printf("\nstart poses (trajectory.q_initial, rad):\n");
  for (std::size_t i = 0; i < starts.size(); ++i) {
    std::printf("  %2zu:", i);
    for (int j = 0; j < lwr::kNumJoints; ++j) std::printf("%c%.4f", j ? ',' : ' ', starts[i][j]);
    std::printf("\n");
  }
  if (!cands.empty() && good(cands.front()) && feasible(cands.front())) {
    const Candidate& b = cands.front();
    std::printf("\nbest: --obstacle.center %.4f,%.4f,%.4f --trajectory.q_initial", b.center.x(), b.center.y(),
                b.center.z());
    for (int j = 0; j < lwr::kNumJoints; ++j) std::printf("%c%.4f", j ? ',' : ' ', b.q0[j]);
    std::printf("\n");
  }
}

}  // namespace

namespace lwr::app {

int runTrendSearch(const Scenario& scenario, bool quick, bool poses) {
  Scenario base = scenario;
  const LwrParameters params = loadScenarioModel(base);
  const Model model = buildModel(params);
  const std::vector<Vec7> starts = startPoses(base, params, model, poses);
  std::vector<Candidate> cands;
  for (std::size_t pose = 0; pose < starts.size(); ++pose) {
    base.trajectory.q_initial = starts[pose];
    addCandidates(base, params, searchGrid(quick, poses), static_cast<int>(pose), cands);
  }
  std::fprintf(stderr, "lwr-scene-search: %zu candidates, 3 runs each\n", cands.size());
  evaluateAll(base, cands);
  rank(cands);
  printResults(cands, starts);
  return 0;
}

}  // namespace lwr::app
