// The controller tick makes no heap allocation (docs/simulation.md, "Detection
// and reaction"): model terms, task update, observer (eq. 7), monitor (eqs. 23,
// 25), the collision pipeline (docs/pipeline.md) and each strategy's torque (with
// the pipeline's estimate, suppressed or not), over states in and out of collision. The
// benchmark reports the same count; this test fails if it is ever nonzero.
#include <gtest/gtest.h>

#include "model/all_terms.h"
#include "strategies/collision_monitor.h"
#include "strategies/collision_pipeline.h"
#include "strategies/momentum_observer.h"
#include "strategies/strategy.h"
#include "tests/alloc_counter.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

TEST(ControllerTick, MakesNoHeapAllocation) {
  const Model model = buildModel(test::defaultParams());
  test::StateSampler sampler(test::defaultParams(), 11);
  struct Case {
    const char* strategy;
    double r_relax, r_abort;
    const char* spike_filter = "consecutive";
    int spike_ticks = 1;
  };
  for (const Case& c : {Case{"none", 0, 0}, Case{"nullspace", 0, 0}, Case{"relax", 3.0, 0}, Case{"relax", 3.0, 4.0},
                        Case{"reflex", 0, 0}, Case{"stop", 0, 0}, Case{"retract", 0, 0}, Case{"nullspace", 0, 0, "median", 5},
                        Case{"nullspace", 0, 0, "consecutive", 3}}) {
    CartesianInverseDynamics task(model, Mat3::Identity(), 170.0, 20.0);
    MomentumObserver observer(Vec7::Constant(100.0), 1e-3);
    MonitorConfig th;
    th.r_low << 2, 2, 1, 1, 1, 0.4, 0.4;
    th.r_relax = c.r_relax;
    th.r_abort = c.r_abort;
    th.spike_filter = c.spike_filter;  // the median's window is taken at construction
    th.spike_ticks = c.spike_ticks;
    CollisionMonitor monitor(th);
    StrategyConfig config;
    config.kind = c.strategy;
    auto strategy = makeStrategy(config, ControlConfig{}, task);
    CollisionPipeline pipeline(PipelineConfig{}, test::defaultParams().capsules, 1e-3);
    Data d;
    std::vector<test::RandomState> states;
    for (int i = 0; i < 64; ++i) states.push_back(sampler.next());
    Vec7 tau = Vec7::Zero();
    const long before = g_allocations.load();
    for (int i = 0; i < 64; ++i) {
      const test::RandomState& s = states[i];
      computeAllTerms(model, d, s.q, s.qd);
      task.updateTask(d, s.qd, TaskReference{});
      // Every other tick "in collision", with a residual growing past r_relax and r_abort.
      const Vec7 r = observer.update(d.M, d.CTqd, d.g, s.qd, tau) + ((i & 1) ? Vec7(0.2 * i * s.x) : Vec7::Zero());
      monitor.update(0.0, r);
      // Isolation, localisation, identification while detecting; classification every tick.
      const PipelineEstimate& estimate = pipeline.update(model, d, r, monitor);
      tau = strategy->torque({0.0, s.q, s.qd, r, monitor, d, &estimate, (i % 4) == 1});
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << c.strategy << " " << c.r_relax << " " << c.r_abort << " "
                                                << c.spike_filter << " " << c.spike_ticks;
    EXPECT_TRUE(tau.allFinite());
  }
}

}  // namespace
}  // namespace lwr
