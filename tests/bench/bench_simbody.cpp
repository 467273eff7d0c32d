// lwr-bench-simbody: what Simbody offers a user for the same terms (its own
// binary: Simbody code needs -UNDEBUG, and the Eigen benchmarks must not be
// timed with assertions on), against the Eigen O(n) Cᵀq̇ in the same run; and
// the plant's simulation speed with and without the rotor constraint.
#include "model/simbody_plant.h"
// Eigen side after Simbody (docs/design.md sec. 9.3).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "model/coriolis.h"
#include "model/crba.h"
#include "model/gravity.h"
#include "experiments/sim/simulator.h"
#include "experiments/sim/start_checks.h"
#include "tests/bench/bench_states.h"
#include "tests/bench/ratio_reporter.h"

namespace lwr::bench {
namespace {

const LwrParameters& params() {
  static const LwrParameters p = loadLwrParameters(defaultModelFile());
  return p;
}

const States& states() {
  static const States s(params());
  return s;
}

struct Plant {
  SimbodyPlant plant{params()};
  SimTK::State state;
  Plant() { state = plant.initialize(); }
};
Plant& plant() {
  static Plant p;
  return p;
}

void BM_Simbody_RealizePosition_CalcM(benchmark::State& st) {
  Plant& p = plant();
  SimTK::Matrix M;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    p.plant.setJointState(p.state, states().q[i], states().qd[i]);
    p.plant.system().realize(p.state, SimTK::Stage::Position);
    p.plant.matter().calcM(p.state, M);
    benchmark::DoNotOptimize(&M(0, 0));
  }
}
void BM_Simbody_RealizeVelocity_Cqd(benchmark::State& st) {
  Plant& p = plant();
  SimTK::Vector residual;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    p.plant.setJointState(p.state, states().q[i], states().qd[i]);
    p.plant.system().realize(p.state, SimTK::Stage::Velocity);
    p.plant.matter().calcResidualForceIgnoringConstraints(p.state, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(),
                                                          SimTK::Vector(), residual);
    benchmark::DoNotOptimize(&residual[0]);
  }
}
void BM_Simbody_RealizeAcceleration(benchmark::State& st) {
  Plant& p = plant();
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    p.plant.setJointState(p.state, states().q[i], states().qd[i]);
    p.plant.system().realize(p.state, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(&p.state.getUDot()[0]);
  }
}
// Baseline (c): Cᵀq̇ = ∂T/∂q by central differences of calcKineticEnergy.
void BM_Simbody_CTqd_FiniteDiffT(benchmark::State& st) {
  Plant& p = plant();
  const double h = 1e-6;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    Vec7 r;
    for (int j = 0; j < kNumJoints; ++j) {
      Vec7 q = states().q[i];
      q[j] += h;
      p.plant.setJointState(p.state, q, states().qd[i]);
      p.plant.system().realize(p.state, SimTK::Stage::Velocity);
      const double tp = p.plant.matter().calcKineticEnergy(p.state);
      q[j] -= 2 * h;
      p.plant.setJointState(p.state, q, states().qd[i]);
      p.plant.system().realize(p.state, SimTK::Stage::Velocity);
      r[j] = (tp - p.plant.matter().calcKineticEnergy(p.state)) / (2 * h);
    }
    benchmark::DoNotOptimize(r.data());
  }
}
void BM_Eigen_CTqd_ON(benchmark::State& st) {
  static const Model model = buildModel(params());
  Data d;
  int n = 0;
  for (auto _ : st) {
    const int i = n++ & (States::kCount - 1);
    benchmark::DoNotOptimize(coriolisTransposeTimesVelocity(model, d, states().q[i], states().qd[i]).data());
  }
}

// A 1 kHz zero-order-hold computed-torque controller around a joint sinusoid
// (the plant's own Eigen model), so the arm moves about as fast as in the
// paper and both plants below follow the same motion.
class JointPd : public SimTK::PeriodicEventHandler {
 public:
  JointPd(const SimbodyPlant& plant, const Model& model) : PeriodicEventHandler(1e-3), plant_(plant), model_(model) {}
  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override {
    const Vec7 q = plant_.jointQ(s), qd = plant_.jointU(s);
    Vec7 q_ref;
    for (int i = 0; i < kNumJoints; ++i) q_ref[i] = 0.4 + 0.8 * std::sin(2 * M_PI * 0.9 * s.getTime() + i);
    Data d;
    const Vec7 tau = crba(model_, d, q) * (400.0 * (q_ref - q) - 40.0 * qd) +
                     coriolisTimesVector(model_, d, q, qd, qd) + computeGravity(model_, d, q);
    plant_.setJointTorques(s, tau);
  }

 private:
  const SimbodyPlant& plant_;
  const Model& model_;
};

// Simulated 1.1 s (the paper's run length) with RK-Merson, accuracy 1e-6,
// step at most 1 ms. Reports the real-time factor (simulated s per wall s).
void simulate(benchmark::State& st, const LwrParameters& p, RotorModel rotors) {
  const Model model = buildModel(p);
  for (auto _ : st) {
    SimbodyPlant plant(p, rotors);
    plant.system().addEventHandler(new JointPd(plant, model));
    SimTK::State s = plant.initialize();
    Vec7 q0;
    q0 << 0.0, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0;
    plant.setJointState(s, q0, Vec7::Zero());
    SimTK::RungeKuttaMersonIntegrator integ(plant.system());
    integ.setAccuracy(1e-6);
    integ.setMaximumStepSize(1e-3);
    SimTK::TimeStepper ts(plant.system(), integ);
    ts.initialize(s);
    ts.stepTo(1.1);
    benchmark::DoNotOptimize(ts.getState().getQ()[0]);
    st.counters["steps"] = integ.getNumStepsTaken();
  }
  st.counters["realtime_factor"] = benchmark::Counter(1.1 * st.iterations(), benchmark::Counter::kIsRate);
}
void BM_Simbody_Plant_ImplicitArmature(benchmark::State& st) { simulate(st, params(), RotorModel::ImplicitArmature); }
void BM_Simbody_Plant_RotorConstraint(benchmark::State& st) { simulate(st, params(), RotorModel::ConstrainedBodies); }
void BM_Simbody_Plant_LinkOnly(benchmark::State& st) {
  LwrParameters p = params();
  p.rotor_inertia_kg_m2.setZero();  // a different (lighter) arm: for the cost of the rotors only
  simulate(st, p, RotorModel::ConstrainedBodies);  // B = 0: no rotor bodies, no constraint
}

// The paper's scene (default scenario: line, sphere, Cartesian controller at
// 1 kHz, events), one 1.1 s run per iteration.
void scene(benchmark::State& st, const std::string& integrator, const std::string& rotors, double rotor_scale,
           double stiffness_N_per_m = 1e4) {
  Scenario sc;
  sc.integrator.kind = integrator;
  sc.obstacle.stiffness = stiffness_N_per_m;
  sc.plant.rotor_model = rotors;
  sc.model.rotor_inertia_scale = rotor_scale;
  SimulationStats stats;
  std::string status;
  for (auto _ : st) {
    const RunResult r = simulateRun(sc, params(), params(), &stats);
    status = r.status.text();
    benchmark::DoNotOptimize(r.q.back().data());
  }
  st.counters["steps"] = static_cast<double>(stats.steps);
  st.counters["realizations"] = static_cast<double>(stats.realizations);
  st.counters["realtime_factor"] = benchmark::Counter(sc.totalDuration() * st.iterations(), benchmark::Counter::kIsRate);
  if (status != RunStatus().text()) st.SetLabel(status);
}
void BM_Scene_RKMerson(benchmark::State& st) { scene(st, "rk-merson", "implicit", 1.0); }
void BM_Scene_RK3(benchmark::State& st) { scene(st, "rk3", "implicit", 1.0); }
void BM_Scene_Verlet(benchmark::State& st) { scene(st, "verlet", "implicit", 1.0); }
void BM_Scene_CPodes(benchmark::State& st) { scene(st, "cpodes", "implicit", 1.0); }
void BM_Scene_RKMerson_ConstrainedRotors(benchmark::State& st) { scene(st, "rk-merson", "constrained", 1.0); }
void BM_Scene_RKMerson_LinkOnly(benchmark::State& st) { scene(st, "rk-merson", "implicit", 0.0); }
// SUNDIALS CVODE (BDF and Adams), on the paper's sphere and on a 1e7 N/m one.
void BM_Scene_CVODE_BDF(benchmark::State& st) { scene(st, "cvode", "implicit", 1.0); }
void BM_Scene_CVODE_Adams(benchmark::State& st) { scene(st, "cvode-adams", "implicit", 1.0); }
void BM_Scene_Stiff1e7_RKMerson(benchmark::State& st) { scene(st, "rk-merson", "implicit", 1.0, 1e7); }
void BM_Scene_Stiff1e7_CVODE_BDF(benchmark::State& st) { scene(st, "cvode", "implicit", 1.0, 1e7); }
// The start checks of every run (experiments/sim/start_checks.h): the
// default scene's line and a line of 0.5 m, both inside the limits (89 and
// 51 IK samples).
void startChecks(benchmark::State& st, double length_m) {
  Scenario sc;
  sc.trajectory.length = length_m;
  for (auto _ : st) checkStart(sc, params(), params());
}
void BM_StartChecks_DefaultScene(benchmark::State& st) { startChecks(st, 0.89); }
void BM_StartChecks_ReachableLine(benchmark::State& st) { startChecks(st, 0.5); }
BENCHMARK(BM_StartChecks_DefaultScene)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StartChecks_ReachableLine)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scene_RKMerson)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_RK3)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_Verlet)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_CPodes)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_CVODE_BDF)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_CVODE_Adams)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_Stiff1e7_RKMerson)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_Stiff1e7_CVODE_BDF)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_RKMerson_ConstrainedRotors)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scene_RKMerson_LinkOnly)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK(BM_Eigen_CTqd_ON)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Simbody_RealizePosition_CalcM)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Simbody_RealizeVelocity_Cqd)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Simbody_RealizeAcceleration)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Simbody_CTqd_FiniteDiffT)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Simbody_Plant_ImplicitArmature)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Simbody_Plant_RotorConstraint)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Simbody_Plant_LinkOnly)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace lwr::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  lwr::bench::RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  std::printf("\nRatios (same run; > 1 means the left one is slower):\n");
  rep.ratio("BM_Simbody_CTqd_FiniteDiffT", "BM_Eigen_CTqd_ON", "(target >= 100)");
  rep.ratio("BM_Simbody_RealizeVelocity_Cqd", "BM_Eigen_CTqd_ON", "");
  rep.ratio("BM_Simbody_RealizePosition_CalcM", "BM_Eigen_CTqd_ON", "");
  rep.ratio("BM_Simbody_Plant_RotorConstraint", "BM_Simbody_Plant_LinkOnly", "(cost of constrained rotors)");
  rep.ratio("BM_Simbody_Plant_ImplicitArmature", "BM_Simbody_Plant_LinkOnly", "(cost of implicit rotors)");
  rep.ratio("BM_Simbody_Plant_RotorConstraint", "BM_Simbody_Plant_ImplicitArmature", "");
  rep.ratio("BM_Scene_RKMerson_ConstrainedRotors", "BM_Scene_RKMerson", "");
  rep.ratio("BM_Scene_RKMerson", "BM_Scene_RKMerson_LinkOnly", "");
  rep.ratio("BM_Scene_CVODE_BDF", "BM_Scene_RKMerson", "(default accuracy; not the same error: see --study integrators)");
  rep.ratio("BM_Scene_CVODE_Adams", "BM_Scene_RKMerson", "");
  rep.ratio("BM_Scene_CPodes", "BM_Scene_CVODE_BDF", "(two BDF codes, both restarted every tick)");
  rep.ratio("BM_Scene_Stiff1e7_CVODE_BDF", "BM_Scene_Stiff1e7_RKMerson", "(1e7 N/m sphere)");
  rep.ratio("BM_StartChecks_DefaultScene", "BM_Scene_RKMerson", "(start checks / one run; target <= 0.02)");
  rep.ratio("BM_StartChecks_ReachableLine", "BM_Scene_RKMerson", "");
  if (rep.has("BM_Scene_RKMerson"))
    std::printf("  paper scene, RK-Merson, implicit rotors: %.2fx faster than real time (target >= 3)\n",
                1100.0 / (rep.ns("BM_Scene_RKMerson") / 1e6));
  benchmark::Shutdown();
  return 0;
}
