#pragma once
// The reason stored with a run that stops for its state (docs/design.md
// sec. 3): when, which joint, and what was in contact then, so that a
// runaway caused by a start inside the obstacle or a too stiff contact says so.
#include <string>

#include "analysis/run_result.h"
#include "contact/contact_snapshot.h"

namespace lwr {

// "runaway joint speed: joint 4 at 123 rad/s at t = 0.026 s (the simulation
// stops above 100 rad/s); in contact then: link 4 (12.0 mm deep)". `contact`
// is the contact at that instant (nullptr without an obstacle).
std::string runawayReason(double t_s, const Vec7& qd, double limit_rad_per_s, const ContactSnapshot* contact);

// "non-finite joint state: joint 2 (q = nan rad, qd = inf rad/s) at t = ...;
// in contact at the last tick (t = ... s): ..." from the last recorded row
// of `record` (the state itself can no longer be evaluated).
std::string nonFiniteReason(double t_s, const Vec7& q, const Vec7& qd, const RunResult& record);

// "more than 10000 integrator steps (integrator.max_steps_per_tick) in the
// control period from t = 0.371 s, at t = 0.3710000012 s: ..." for a run
// that spent its step budget (docs/options.md) within one period.
std::string stepBudgetReason(long budget, double tick_t_s, double t_s);

}  // namespace lwr
