// Bounded work (docs/design.md sec. 12, docs/options.md): the work estimate
// of a run (control ticks, integrator steps at its step bound) refused above
// its limits unless checks.allow_long, the floor of integrator.max_step, and
// the budget of integrator steps per control tick that ends a runaway run
// deterministically. Before these, `--disturbance.force 1e300,0,0` on a link
// and `--integrator.max_step 1e-300` ran for minutes, and a duration of 1e6 s
// was accepted without a word.
#include <gtest/gtest.h>

#include <string>

#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"

namespace lwr {
namespace {

std::string refusal(const Scenario& s) {
  try {
    checkWorkEstimate(s);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

std::string validationError(Scenario s) {
  try {
    validateScenario(s);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST(WorkEstimate, TicksAndStepBoundOfTheDefaultScene) {
  const Scenario s;
  const WorkEstimate w = workEstimate(s);
  EXPECT_DOUBLE_EQ(w.ticks, 1.1 * 1000.0);       // (0.1 + 0.9 + 0.1) s at 1 kHz
  EXPECT_DOUBLE_EQ(w.step_bound, 1.1 / 0.001);   // max_step 0: one control period
  EXPECT_EQ(refusal(s), "");
  Scenario fine = s;
  fine.integrator.max_step = 1e-4;
  EXPECT_DOUBLE_EQ(workEstimate(fine).step_bound, 1.1 / 1e-4);
}

TEST(WorkEstimate, LongRunsAreRefusedUnlessAllowed) {
  for (const char* option : {"duration", "rest_after"}) {
    Scenario s;
    (std::string(option) == "duration" ? s.trajectory.duration : s.trajectory.rest_after) = 1e6;
    const std::string e = refusal(s);
    EXPECT_CONTAINS(e, "trajectory.duration");
    EXPECT_CONTAINS(e, "control ticks");
    EXPECT_CONTAINS(e, "allowed: at most 100000 without --allow-long (checks.allow_long = true)");
    s.checks.allow_long = true;
    EXPECT_EQ(refusal(s), "") << option;
  }
  Scenario fast;
  fast.control.rate = 1e5;  // 110000 ticks on the default path
  EXPECT_CONTAINS(refusal(fast), "110000 control ticks");
  // The limit itself is allowed: 100 s at 1 kHz.
  Scenario at_limit;
  at_limit.trajectory.rest_after = 99.0;
  EXPECT_EQ(workEstimate(at_limit).ticks, 1e5);
  EXPECT_EQ(refusal(at_limit), "");
  at_limit.trajectory.rest_after = 99.002;
  EXPECT_CONTAINS(refusal(at_limit), "control.rate");
  // The step bound: 1.1 s / 1e-6 s.
  Scenario small_steps;
  small_steps.integrator.max_step = 1e-6;
  EXPECT_CONTAINS(refusal(small_steps), "integrator.max_step: the run asks for at least 1100000 integrator steps");
  small_steps.checks.allow_long = true;
  EXPECT_EQ(refusal(small_steps), "");
}

// runScenario refuses before simulating anything (a start check), exit 2.
TEST(WorkEstimate, RunScenarioRefusesBeforeItRuns) {
  Scenario s;
  s.trajectory.duration = 1e6;
  EXPECT_THROW(runScenario(s), OptionError);
}

TEST(MaxStepFloor, BelowTheFloorIsRefusedAtValidation) {
  Scenario s;
  s.integrator.max_step = 1e-300;
  EXPECT_CONTAINS(validationError(s), "integrator.max_step: 1e-300 s is below the floor of 1e-07 s; allowed: 0");
  s.integrator.max_step = 9.99e-8;
  EXPECT_CONTAINS(validationError(s), "below the floor");
  s.integrator.max_step = kMinMaxStep_s;
  EXPECT_EQ(validationError(s), "");
  s.integrator.max_step = 0.0;  // one control period
  EXPECT_EQ(validationError(s), "");
}

// A step bound of a quarter period forces at least 4 steps per tick: a
// budget of 2 fails the run at its first period, naming the option; the
// default budget lets it run.
TEST(StepBudget, ARunPastItsBudgetFailsWithItsReason) {
  for (const char* integrator : {"rk-merson", "cvode"}) {
    Scenario s;
    s.integrator.kind = integrator;
    s.integrator.max_step = 0.25e-3;
    s.trajectory.duration = 0.05;
    s.trajectory.rest_before = s.trajectory.rest_after = 0.0;
    s.trajectory.length = 0.01;
    s.integrator.max_steps_per_tick = 2;
    const RunResult failed = runScenario(s);
    EXPECT_FALSE(failed.status.ok()) << integrator;
    EXPECT_CONTAINS(failed.status.text(), "integrator.max_steps_per_tick");
    EXPECT_CONTAINS(failed.status.text(), "more than 2 integrator steps");
    s.integrator.max_steps_per_tick = IntegratorConfig{}.max_steps_per_tick;
    EXPECT_TRUE(runScenario(s).status.ok()) << integrator;
  }
}

// A force of 1e300 N on link 4 drove the step size towards zero without
// end; now it is a failed run, whatever the integrator.
TEST(StepBudget, AHugeForceEndsPromptly) {
  for (const char* integrator : {"rk-merson", "verlet", "cvode", "cvode-adams"}) {
    Scenario s;
    s.integrator.kind = integrator;
    s.disturbance.link = 4;
    s.disturbance.force = Vec3(1e300, 0, 0);
    s.integrator.max_steps_per_tick = 500;  // the default 10000 too, in about 3 s (lwr-sim)
    const RunResult run = runScenario(s);
    EXPECT_FALSE(run.status.ok()) << integrator;
  }
}

}  // namespace
}  // namespace lwr
