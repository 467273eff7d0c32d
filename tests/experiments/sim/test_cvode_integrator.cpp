// SUNDIALS CVODE as the plant's integrator: the solver wrapper on
// closed-form problems, then the paper's scene (test 1 path, strategy none)
// against Runge-Kutta-Merson, root localisation against bisection, and
// Simbody's bundled CPodes in the same binary (docs/design.md sec. 9.2: the two
// SUNDIALS versions must not collide).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "experiments/sim/cvode_solver.h"
#include "experiments/sim/simulator.h"
#include "tests/experiments/sim/scene_reference.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

// y'' = −y as y = (x, v) from (1, 0): x = cos t. Root g = x at t = π/2.
TEST(CvodeSolver, HarmonicOscillatorAndItsRoot) {
  for (CvodeMethod method : {CvodeMethod::Bdf, CvodeMethod::Adams}) {
    CvodeOptions o;
    o.method = method;
    o.rel_tol = 1e-11;
    o.abs_tol = 1e-12;
    CvodeSolver solver(
        2, 1, o,
        [](double, const double* y, double* yd) {
          yd[0] = y[1];
          yd[1] = -y[0];
          return 0;
        },
        [](double, const double* y, double* g) {
          g[0] = y[0];
          return 0;
        });
    double y[2] = {1.0, 0.0};
    solver.reinitialize(0.0, y);
    CvodeSolver::Result r = solver.advance(3.0, y);
    ASSERT_TRUE(r.root);
    EXPECT_NEAR(r.t, M_PI / 2, 1e-9);
    EXPECT_EQ(r.roots_found[0], -1);  // x falls through zero
    EXPECT_NEAR(y[1], -1.0, 1e-8);
    r = solver.advance(3.0, y);  // on to the stop time (the next root is at 3π/2)
    EXPECT_FALSE(r.root);
    EXPECT_DOUBLE_EQ(r.t, 3.0);
    EXPECT_NEAR(y[0], std::cos(3.0), 1e-8);
    EXPECT_NEAR(y[1], -std::sin(3.0), 1e-8);
    EXPECT_GT(solver.counters().steps, 10);
  }
}

// A stiff linear system, y1' = −1e6 (y1 − cos t), y2' = −y2: BDF follows the
// slow manifold y1 ≈ cos t + 1e-6 sin t with few steps; counters survive
// re-initialisations; the Jacobian kept across restarts gives the same
// answer with fewer Jacobian builds.
TEST(CvodeSolver, StiffProblemAndRestarts) {
  long builds[2] = {0, 0};
  for (bool reuse : {false, true}) {
    CvodeOptions o;
    o.rel_tol = 1e-8;
    o.abs_tol = 1e-10;
    o.reuse_jacobian = reuse;
    CvodeSolver solver(
        2, 0, o,
        [](double t, const double* y, double* yd) {
          yd[0] = -1e6 * (y[0] - std::cos(t));
          yd[1] = -y[1];
          return 0;
        },
        nullptr);
    double y[2] = {1.0, 1.0};
    long steps_before = 0;
    for (int k = 0; k < 10; ++k) {
      solver.reinitialize(0.1 * k, y);
      const CvodeSolver::Result r = solver.advance(0.1 * (k + 1), y);
      EXPECT_FALSE(r.root);
      EXPECT_GT(solver.counters().steps, steps_before);  // totals keep growing across restarts
      steps_before = solver.counters().steps;
    }
    EXPECT_NEAR(y[0], std::cos(1.0) + 1e-6 * std::sin(1.0), 1e-7) << reuse;
    EXPECT_NEAR(y[1], std::exp(-1.0), 1e-7) << reuse;
    EXPECT_LT(solver.counters().steps, 2000);  // an explicit method would need ~5e5
    builds[reuse] = solver.counters().jacobian_evaluations;
  }
  EXPECT_GE(builds[0], 10);  // one per restart at least
  EXPECT_GT(builds[1], 0);
  EXPECT_LT(builds[1], builds[0]);
}

TEST(CvodeSolver, AFailingRightHandSideThrowsWithTheFlagName) {
  CvodeSolver solver(1, 0, CvodeOptions{}, [](double, const double*, double*) { return -1; }, nullptr);
  double y[1] = {0.0};
  solver.reinitialize(0.0, y);
  try {
    solver.advance(1.0, y);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CV_"), std::string::npos) << e.what();
  }
}

// --- The paper's scene -----------------------------------------------------------

Scenario sceneWith(const std::string& integrator, double accuracy) {
  Scenario sc;  // the default scene: the paper's test 1 path and sphere
  sc.strategy.kind = "none";
  sc.integrator.kind = integrator;
  sc.integrator.accuracy = accuracy;
  return sc;
}

double firstContactTime(const RunResult& r) {
  for (std::size_t k = 0; k < r.numTicks(); ++k)
    if (r.penetration[k].maxCoeff() > 0.0) return r.t[k];
  return NAN;
}

std::vector<RunEvent> contactEvents(const RunResult& r) {
  std::vector<RunEvent> out;
  for (const RunEvent& e : r.events)
    if (e.kind == "contact_onset" || e.kind == "contact_loss") out.push_back(e);
  return out;
}

class CvodeScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rk = new RunResult(simulateRun(sceneWith("rk-merson", 1e-10), test::defaultParams(), test::defaultParams()));
    cvode = new RunResult(simulateRun(sceneWith("cvode", 1e-12), test::defaultParams(), test::defaultParams(), &stats));
    std::printf("CVODE BDF at 1e-12: %ld steps, %ld right-hand sides\n", stats.steps, stats.realizations);
  }
  static void TearDownTestSuite() {
    delete rk;
    delete cvode;
  }
  static RunResult* rk;
  static RunResult* cvode;
  static SimulationStats stats;  // of the CVODE run
};
SimulationStats CvodeScene::stats;
RunResult* CvodeScene::rk = nullptr;
RunResult* CvodeScene::cvode = nullptr;

TEST_F(CvodeScene, TheSameRecordAsTheSimbodyIntegrators) {
  ASSERT_TRUE(rk->status.ok()) << rk->status.text();
  ASSERT_TRUE(cvode->status.ok()) << cvode->status.text();
  ASSERT_EQ(cvode->numTicks(), rk->numTicks());
  for (std::size_t k = 0; k < rk->numTicks(); ++k) ASSERT_EQ(cvode->t[k], rk->t[k]);
  EXPECT_EQ(cvode->tau.size(), rk->tau.size());
  EXPECT_EQ(cvode->r.size(), rk->r.size());
  EXPECT_EQ(cvode->contact_force.size(), rk->contact_force.size());
  EXPECT_EQ(contactEvents(*cvode).size(), contactEvents(*rk).size());
  // Restarted every tick: at least one step per control interval, and the
  // counters are totals over all of them (CVODE's own reset at each restart).
  EXPECT_GE(stats.steps, static_cast<long>(cvode->numTicks()) - 1);
  EXPECT_GT(stats.realizations, stats.steps);
  EXPECT_EQ(stats.contact_events, static_cast<long>(contactEvents(*cvode).size()));
}

TEST_F(CvodeScene, StatesBeforeTheFirstContactAgreeTo1e8) {
  const double t_contact = firstContactTime(*rk);
  ASSERT_GT(t_contact, 0.1);
  double worst_q = 0.0, worst_qd = 0.0;
  for (std::size_t k = 0; k < rk->numTicks() && rk->t[k] < t_contact; ++k) {
    worst_q = std::max(worst_q, (cvode->q[k] - rk->q[k]).cwiseAbs().maxCoeff());
    worst_qd = std::max(worst_qd, (cvode->qd[k] - rk->qd[k]).cwiseAbs().maxCoeff());
  }
  std::printf("before contact: max |dq| %.2e rad, max |dqd| %.2e rad/s\n", worst_q, worst_qd);
  EXPECT_LE(worst_q, 1e-8);
  EXPECT_LE(worst_qd, 1e-8);
}

TEST_F(CvodeScene, PeakContactForceWithinOnePercent) {
  const double a = peakForce(*rk), b = peakForce(*cvode);
  std::printf("peak contact force: RK-Merson %.6f N, CVODE %.6f N\n", a, b);
  EXPECT_GT(a, 10.0);
  EXPECT_NEAR(b, a, 0.01 * a);
}

TEST_F(CvodeScene, OnsetAndLossTimesWithin1e5) {
  const std::vector<RunEvent> a = contactEvents(*rk), b = contactEvents(*cvode);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 2u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].index, b[i].index);
    EXPECT_NEAR(b[i].t_s, a[i].t_s, 1e-5) << a[i].kind << " of link " << a[i].index;
  }
}

// CVODE's roots against the gap bisected on an independent re-integration of
// the interval (tight RK-Merson from the recorded row).
TEST_F(CvodeScene, RootsWithin1e6OfBisection) {
  const Scenario sc = sceneWith("cvode", 1e-12);
  const double dt = sc.controlPeriod();
  for (const RunEvent& e : contactEvents(*cvode)) {
    const std::size_t k = static_cast<std::size_t>(std::floor(e.t_s / dt));
    ASSERT_LT(k + 1, cvode->numTicks());
    const double t_bisect = bisectContactTime(sc, *cvode, k, e.index - 1);
    std::printf("%s of link %d: CVODE root %.9f s, bisection %.9f s\n", e.kind.c_str(), e.index, e.t_s, t_bisect);
    EXPECT_NEAR(e.t_s, t_bisect, 1e-6) << e.kind << " of link " << e.index;
  }
}

// Both SUNDIALS in one process: Simbody's CPodes (its bundled 2.3) and then
// CVODE (6.x) again, each giving the scene's peak force.
TEST_F(CvodeScene, SimbodysCPodesStillWorksInTheSameBinary) {
  const RunResult cp = simulateRun(sceneWith("cpodes", 1e-6), test::defaultParams(), test::defaultParams());
  ASSERT_TRUE(cp.status.ok()) << cp.status.text();
  EXPECT_NEAR(peakForce(cp), peakForce(*rk), 0.01 * peakForce(*rk));
  const RunResult adams = simulateRun(sceneWith("cvode-adams", 1e-7), test::defaultParams(), test::defaultParams());
  ASSERT_TRUE(adams.status.ok()) << adams.status.text();
  EXPECT_NEAR(peakForce(adams), peakForce(*rk), 0.01 * peakForce(*rk));
}

// A 1e9 N/m sphere makes the link chatter on it; the root functions must
// neither stop CVODE (close roots) nor report a root twice: per link, onset
// and loss alternate, starting with an onset.
TEST(CvodeStiffContact, ChatterGivesAlternatingEventsAndNoFailure) {
  Scenario sc = sceneWith("cvode", 1e-5);
  sc.obstacle.stiffness = 1e9;
  const RunResult r = simulateRun(sc, test::defaultParams(), test::defaultParams());
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const std::vector<RunEvent> events = contactEvents(r);
  EXPECT_GT(events.size(), 10u);  // it does chatter
  std::map<int, std::string> last;
  for (const RunEvent& e : events) {
    const std::string expected = last[e.index] == "contact_onset" ? "contact_loss" : "contact_onset";
    ASSERT_EQ(e.kind, expected) << "link " << e.index << " at t = " << e.t_s;
    last[e.index] = e.kind;
  }
}

}  // namespace
}  // namespace lwr
