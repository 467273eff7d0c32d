// lwr-bench-dynamics: the Eigen kernels, the baselines a user would otherwise
// use for Cᵀq̇, and Orocos KDL's solvers for the same arm, in one run, with
// ratios printed at the end. KDL's outputs are first checked against the
// Eigen kernels (1e-9, norm-wise); the program refuses to time a peer that
// computes something else.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <atomic>
#include <new>
#include <random>

// Counts heap allocations, to show that a controller tick makes none.
#include "tests/alloc_counter.h"

#include "model/all_terms.h"
#include "model/coriolis.h"
#include "model/crba.h"
#include "model/gravity.h"
#include "model/jacobian.h"
#include "model/rnea.h"
#include "strategies/collision_monitor.h"
#include "strategies/momentum_observer.h"
#include "strategies/strategy.h"
#include "tests/bench/bench_states.h"
#include "tests/bench/kdl_chain.h"
#include "tests/bench/ratio_reporter.h"

namespace lwr::bench {
namespace {

const LwrParameters& params() {
  static const LwrParameters p = loadLwrParameters(defaultModelFile());
  return p;
}
const Model& model() {
  static const Model m = buildModel(params());
  return m;
}
const States& states() {
  static const States s(params());
  return s;
}

// ---------------------------------------------------------------- Eigen ---
// The shared first step of every kernel: R_k = R_tree,k Rz(q_k), 7 sin/cos pairs.
void BM_JointTransforms(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) {
    updateJointTransforms(model(), d, states().q[n++ & (States::kCount - 1)]);
    benchmark::DoNotOptimize(d.R[6].data());
  }
}
void BM_RNEA(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    benchmark::DoNotOptimize(rnea(model(), d, states().q[i], states().qd[i], states().x[i]).data());
  }
}
void BM_CRBA_M(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) benchmark::DoNotOptimize(crba(model(), d, states().q[n++ & (States::kCount - 1)]).data());
}
void BM_Gravity(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) benchmark::DoNotOptimize(computeGravity(model(), d, states().q[n++ & (States::kCount - 1)]).data());
}
void BM_Jacobian(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) benchmark::DoNotOptimize(flangeJacobian(model(), d, states().q[n++ & (States::kCount - 1)]).data());
}
void BM_JdotQd(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    Vec6 b = flangeJacobianDotTimesVelocity(model(), d, states().q[i], states().qd[i]);
    benchmark::DoNotOptimize(b.data());
  }
}
void BM_CoriolisTimesVector(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    benchmark::DoNotOptimize(coriolisTimesVector(model(), d, states().q[i], states().qd[i], states().x[i]).data());
  }
}
// The O(n) modified Newton-Euler recursion.
void BM_CTqd_ON(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    benchmark::DoNotOptimize(coriolisTransposeTimesVelocity(model(), d, states().q[i], states().qd[i]).data());
  }
}
// Baseline (a): C built column by column from n calls of the two-velocity
// kernel C(q, q̇) e_i, then Cᵀ q̇.
void BM_CTqd_ViaCMatrix(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    Mat7 C;
    for (int j = 0; j < kNumJoints; ++j)
      C.col(j) = coriolisTimesVector(model(), d, states().q[i], states().qd[i], Vec7::Unit(j));
    Vec7 r = C.transpose() * states().qd[i];
    benchmark::DoNotOptimize(r.data());
  }
}
// Baseline (b): central finite differences of T = ½ q̇ᵀ M q̇ (2n energy evaluations).
void BM_CTqd_FiniteDiffT(benchmark::State& st) {
  Data d;
  int n = 0;
  const double h = 1e-6;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    Vec7 r;
    for (int j = 0; j < kNumJoints; ++j) {
      Vec7 q = states().q[i];
      q[j] += h;
      const double tp = kineticEnergy(model(), d, q, states().qd[i]);
      q[j] -= 2 * h;
      r[j] = (tp - kineticEnergy(model(), d, q, states().qd[i])) / (2 * h);
    }
    benchmark::DoNotOptimize(r.data());
  }
}
// One controller tick's dynamic terms: M, g, C q̇, Cᵀ q̇, J, J̇ q̇.
void BM_ControllerTick_AllTerms(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    computeAllTerms(model(), d, states().q[i], states().qd[i]);
    benchmark::DoNotOptimize(d.M.data());
    benchmark::DoNotOptimize(d.CTqd.data());
  }
}
// The same set from the six separate kernels (each redoes its transforms).
void BM_ControllerTick_Separate(benchmark::State& st) {
  Data d;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    const Vec7& q = states().q[i];
    const Vec7& qd = states().qd[i];
    benchmark::DoNotOptimize(crba(model(), d, q).data());
    benchmark::DoNotOptimize(computeGravity(model(), d, q).data());
    benchmark::DoNotOptimize(coriolisTimesVector(model(), d, q, qd, qd).data());
    benchmark::DoNotOptimize(coriolisTransposeTimesVelocity(model(), d, q, qd).data());
    benchmark::DoNotOptimize(flangeJacobian(model(), d, q).data());
    Vec6 b = flangeJacobianDotTimesVelocity(model(), d, q, qd);
    benchmark::DoNotOptimize(b.data());
  }
}

// One whole controller tick (no plant): model terms, task update, observer
// (eq. 7), monitor (eqs. 23, 25), strategy torque. Half the states are
// "in collision" (a residual above the thresholds) so the reaction paths run.
void controllerTick(benchmark::State& st, const char* name, double r_relax, double r_abort) {
  const Mat3 R0 = Mat3::Identity();
  CartesianInverseDynamics task(model(), R0, 170.0, 20.0);
  MomentumObserver observer(Vec7::Constant(100.0), 1e-3);
  MonitorConfig th;
  th.r_low << 2, 2, 1, 1, 1, 0.4, 0.4;
  th.r_relax = r_relax;
  th.r_abort = r_abort;
  CollisionMonitor monitor(th);
  StrategyConfig config;
    config.kind = name;
    auto strategy = makeStrategy(config, ControlConfig{}, task);
  Data d;
  Vec7 tau_prev = Vec7::Zero();
  int n = 0;
  const long before = g_allocations.load();
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    const Vec7& q = states().q[i];
    const Vec7& qd = states().qd[i];
    computeAllTerms(model(), d, q, qd);
    task.updateTask(d, qd, TaskReference{});
    const Vec7 r = observer.update(d.M, d.CTqd, d.g, qd, tau_prev) + ((i & 1) ? Vec7(3.5 * states().x[i]) : Vec7::Zero());
    monitor.update(0.0, r);
    tau_prev = strategy->torque({0.0, q, qd, r, monitor, d});
    benchmark::DoNotOptimize(tau_prev.data());
  }
  st.counters["allocations_per_tick"] =
      static_cast<double>(g_allocations.load() - before) / static_cast<double>(st.iterations());
}
void BM_Tick_none(benchmark::State& st) { controllerTick(st, "none", 0, 0); }
void BM_Tick_nullspace(benchmark::State& st) { controllerTick(st, "nullspace", 0, 0); }
void BM_Tick_relax(benchmark::State& st) { controllerTick(st, "relax", 3.0, 0); }
void BM_Tick_reflex(benchmark::State& st) { controllerTick(st, "reflex", 0, 0); }
void BM_Tick_stop(benchmark::State& st) { controllerTick(st, "stop", 0, 0); }

// ------------------------------------------------------------------ KDL ---
struct Kdl {
  KDL::Chain chain = makeKdlChain(params());
  KDL::Vector gravity{params().gravity_m_per_s2.x(), params().gravity_m_per_s2.y(), params().gravity_m_per_s2.z()};
  KDL::ChainIdSolver_RNE rne{chain, gravity};
  KDL::ChainDynParam dyn{chain, gravity};
  KDL::ChainJntToJacSolver jac{chain};
  KDL::ChainJntToJacDotSolver jacdot{chain};
  std::array<KDL::JntArray, States::kCount> q, qd, x;
  KDL::JntArray out{kNumJoints};
  KDL::JntSpaceInertiaMatrix H{kNumJoints}, H2{kNumJoints};
  KDL::Jacobian J{kNumJoints};
  KDL::Wrenches f_ext{chain.getNrOfSegments(), KDL::Wrench::Zero()};
  Kdl() {
    for (int n = 0; n < States::kCount; ++n) {
      q[n] = toKdl(states().q[n]);
      qd[n] = toKdl(states().qd[n]);
      x[n] = toKdl(states().x[n]);
    }
  }
};
Kdl& kdl() {
  static Kdl k;
  return k;
}

void BM_KDL_RNE(benchmark::State& st) {
  Kdl& k = kdl();
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    k.rne.CartToJnt(k.q[i], k.qd[i], k.x[i], k.f_ext, k.out);
    benchmark::DoNotOptimize(k.out.data.data());
  }
}
void BM_KDL_JntToMass(benchmark::State& st) {
  Kdl& k = kdl();
  int n = 0;
  for (auto _ : st) {
    k.dyn.JntToMass(k.q[n++ & (States::kCount - 1)], k.H);
    benchmark::DoNotOptimize(k.H.data.data());
  }
}
void BM_KDL_JntToGravity(benchmark::State& st) {
  Kdl& k = kdl();
  int n = 0;
  for (auto _ : st) {
    k.dyn.JntToGravity(k.q[n++ & (States::kCount - 1)], k.out);
    benchmark::DoNotOptimize(k.out.data.data());
  }
}
void BM_KDL_JntToCoriolis(benchmark::State& st) {
  Kdl& k = kdl();
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    k.dyn.JntToCoriolis(k.q[i], k.qd[i], k.out);
    benchmark::DoNotOptimize(k.out.data.data());
  }
}
void BM_KDL_JntToJac(benchmark::State& st) {
  Kdl& k = kdl();
  int n = 0;
  for (auto _ : st) {
    k.jac.JntToJac(k.q[n++ & (States::kCount - 1)], k.J);
    benchmark::DoNotOptimize(k.J.data.data());
  }
}
void BM_KDL_JntToJacDot(benchmark::State& st) {
  Kdl& k = kdl();
  int n = 0;
  KDL::Twist t;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    k.jacdot.JntToJacDot(KDL::JntArrayVel(k.q[i], k.qd[i]), t);
    benchmark::DoNotOptimize(&t);
  }
}
// What a KDL user would do for Cᵀq̇ (KDL has no such solver): Ṁq̇ by central
// differences of JntToMass along q̇, minus JntToCoriolis.
Vec7 kdlCTqd(Kdl& k, int i, double h = 1e-6) {
  KDL::JntArray qp(kNumJoints), qm(kNumJoints);
  qp.data = k.q[i].data + h * k.qd[i].data;
  qm.data = k.q[i].data - h * k.qd[i].data;
  k.dyn.JntToMass(qp, k.H);
  k.dyn.JntToMass(qm, k.H2);
  k.dyn.JntToCoriolis(k.q[i], k.qd[i], k.out);
  return (k.H.data - k.H2.data) * k.qd[i].data / (2 * h) - k.out.data;
}
void BM_KDL_CTqd_MdotFD(benchmark::State& st) {
  Kdl& k = kdl();
  int n = 0;
  for (auto _ : st) {
    Vec7 r = kdlCTqd(k, n++ & (States::kCount - 1));
    benchmark::DoNotOptimize(r.data());
  }
}
void BM_KDL_ControllerTick(benchmark::State& st) {
  Kdl& k = kdl();
  int n = 0;
  KDL::Twist t;
  KDL::JntArray g(kNumJoints);
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    k.dyn.JntToGravity(k.q[i], g);
    Vec7 r = kdlCTqd(k, i);  // also M (at q ± h q̇) and C q̇
    k.dyn.JntToMass(k.q[i], k.H);
    k.jac.JntToJac(k.q[i], k.J);
    k.jacdot.JntToJacDot(KDL::JntArrayVel(k.q[i], k.qd[i]), t);
    benchmark::DoNotOptimize(r.data());
    benchmark::DoNotOptimize(k.H.data.data());
    benchmark::DoNotOptimize(&t);
  }
}

// KDL must compute what the Eigen kernels compute, or its timings mean nothing.
bool kdlAgrees() {
  Kdl& k = kdl();
  Data d;
  double worst = 0.0;
  auto check = [&](const char* what, const auto& a, const auto& b, double tol = 1e-9) {
    const double err = (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
    worst = std::max(worst, err / tol);
    if (err > tol) std::fprintf(stderr, "KDL disagrees on %s: relative error %.3g > %.1g\n", what, err, tol);
  };
  for (int i = 0; i < States::kCount; ++i) {
    const Vec7& q = states().q[i];
    const Vec7& qd = states().qd[i];
    k.rne.CartToJnt(k.q[i], k.qd[i], k.x[i], k.f_ext, k.out);
    check("RNE", Vec7(k.out.data), rnea(model(), d, q, qd, states().x[i]));
    k.dyn.JntToMass(k.q[i], k.H);
    check("JntToMass (+ joint inertia B)", Mat7(k.H.data), crba(model(), d, q));
    k.dyn.JntToGravity(k.q[i], k.out);
    check("JntToGravity", Vec7(k.out.data), computeGravity(model(), d, q));
    k.dyn.JntToCoriolis(k.q[i], k.qd[i], k.out);
    check("JntToCoriolis", Vec7(k.out.data), coriolisTimesVector(model(), d, q, qd, qd));
    k.jac.JntToJac(k.q[i], k.J);
    check("JntToJac", Mat6x7(k.J.data), flangeJacobian(model(), d, q));
    KDL::Twist t;
    k.jacdot.JntToJacDot(KDL::JntArrayVel(k.q[i], k.qd[i]), t);
    Vec6 tv;
    tv << t.vel.x(), t.vel.y(), t.vel.z(), t.rot.x(), t.rot.y(), t.rot.z();
    check("JntToJacDot", tv, flangeJacobianDotTimesVelocity(model(), d, q, qd));
    check("Cᵀq̇ via Ṁ differences", kdlCTqd(k, i), coriolisTransposeTimesVelocity(model(), d, q, qd), 1e-6);
  }
  std::printf("KDL vs Eigen kernels on %d states: worst error / tolerance = %.3g (%s)\n", States::kCount, worst,
              worst <= 1.0 ? "agree" : "DISAGREE");
  return worst <= 1.0;
}

#define LWR_BENCH(fn) BENCHMARK(fn)->Unit(benchmark::kNanosecond)
LWR_BENCH(BM_JointTransforms);
LWR_BENCH(BM_RNEA);
LWR_BENCH(BM_CRBA_M);
LWR_BENCH(BM_Gravity);
LWR_BENCH(BM_Jacobian);
LWR_BENCH(BM_JdotQd);
LWR_BENCH(BM_CoriolisTimesVector);
LWR_BENCH(BM_CTqd_ON);
LWR_BENCH(BM_CTqd_ViaCMatrix);
LWR_BENCH(BM_CTqd_FiniteDiffT);
LWR_BENCH(BM_ControllerTick_AllTerms);
LWR_BENCH(BM_ControllerTick_Separate);
LWR_BENCH(BM_Tick_none);
LWR_BENCH(BM_Tick_nullspace);
LWR_BENCH(BM_Tick_relax);
LWR_BENCH(BM_Tick_reflex);
LWR_BENCH(BM_Tick_stop);
LWR_BENCH(BM_KDL_RNE);
LWR_BENCH(BM_KDL_JntToMass);
LWR_BENCH(BM_KDL_JntToGravity);
LWR_BENCH(BM_KDL_JntToCoriolis);
LWR_BENCH(BM_KDL_JntToJac);
LWR_BENCH(BM_KDL_JntToJacDot);
LWR_BENCH(BM_KDL_CTqd_MdotFD);
LWR_BENCH(BM_KDL_ControllerTick);

}  // namespace
}  // namespace lwr::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  if (!lwr::bench::kdlAgrees()) return 1;
  lwr::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  std::printf("\nRatios (same run; > 1 means the left one is slower):\n");
  rep.ratio("BM_CTqd_ViaCMatrix", "BM_RNEA", "(about n = 7)");
  rep.ratio("BM_CTqd_ViaCMatrix", "BM_CTqd_ON", "(target >= 10)");
  rep.ratio("BM_CTqd_FiniteDiffT", "BM_CTqd_ON", "");
  rep.ratio("BM_CTqd_ON", "BM_RNEA", "(target <= 1)");
  rep.ratio("BM_KDL_RNE", "BM_RNEA", "(target >= 2)");
  rep.ratio("BM_KDL_JntToMass", "BM_CRBA_M", "(target >= 2)");
  rep.ratio("BM_KDL_JntToGravity", "BM_Gravity", "(target >= 2)");
  rep.ratio("BM_KDL_JntToCoriolis", "BM_CoriolisTimesVector", "(target >= 2)");
  rep.ratio("BM_KDL_JntToJac", "BM_Jacobian", "(target >= 2)");
  rep.ratio("BM_KDL_JntToJacDot", "BM_JdotQd", "(target >= 2)");
  rep.ratio("BM_KDL_CTqd_MdotFD", "BM_CTqd_ON", "");
  rep.ratio("BM_KDL_ControllerTick", "BM_ControllerTick_AllTerms", "");
  rep.ratio("BM_ControllerTick_Separate", "BM_ControllerTick_AllTerms", "");
  rep.ratio("BM_KDL_ControllerTick", "BM_Tick_relax", "(KDL's dynamic terms alone vs our whole relax tick)");
  if (rep.has("BM_Tick_relax"))
    std::printf("  whole relax tick (terms + observer + monitor + strategy): %.0f ns (target <= 5000)\n",
                rep.ns("BM_Tick_relax"));
  if (rep.has("BM_ControllerTick_AllTerms"))
    std::printf("  controller tick (M, g, Cq̇, Cᵀq̇, J, J̇q̇): %.0f ns (target <= 3000)\n",
                rep.ns("BM_ControllerTick_AllTerms"));
  benchmark::Shutdown();
  return 0;
}
