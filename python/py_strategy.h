#pragma once
// A reaction strategy written in Python (docs/python.md, "Strategies"): an
// object whose torque(tick) is called at every controller tick, in the place
// of the C++ strategy, with a Tick that shows what a C++ strategy sees
// (strategies/strategy.h: ControlInput, the task of
// strategies/cartesian_controller.h, the strategy section's gains) and the
// built-in torques as helpers. The command it returns is saturated and
// recorded like a C++ strategy's (experiments/sim/controller_tick.cpp).
//
// The simulation runs with the GIL released; torque() takes it for the call.
// An exception raised in Python is kept in the ErrorSlot and ends the run
// (a C++ exception through the integration loop); run() raises it again.
#include <pybind11/pybind11.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "experiments/scenario/scenario.h"
#include "experiments/sim/simulator.h"
#include "strategies/strategy.h"

namespace lwr::pyapi {

// The first error raised in a Python strategy during one run.
struct ErrorSlot {
  std::optional<pybind11::error_already_set> error;
};

class PythonStrategy;

// What torque(tick) receives: valid only during that call (the same object
// every tick, pointing at that tick's values).
struct Tick {
  PythonStrategy* owner = nullptr;
  const ControlInput* in = nullptr;
  const ControlInput& input() const;  // RuntimeError outside torque() / mode()
};

class PythonStrategy : public Strategy {
 public:
  // Called with the GIL released (from simulateRun): takes it.
  PythonStrategy(pybind11::object obj, const Scenario& sc, const CartesianInverseDynamics& task,
                 std::shared_ptr<ErrorSlot> slot);
  ~PythonStrategy() override;
  Vec7 torque(const ControlInput& in) override;
  // obj.mode(tick) if the object has it (a Mode value or name), else the monitor's mode.
  Mode mode(const ControlInput& in) const override;

  // For Tick's attributes and helpers.
  const CartesianInverseDynamics& task() const { return controller_; }
  const StrategyConfig& config() const { return config_; }
  const Vec7& dampingGains() const { return K_V0_; }
  NullProjector projector() const { return projector_; }
  Vec7 damping(const ControlInput& in) const { return dampingTorque(in); }      // eq. (24) without r
  Vec7 nullSpace(const ControlInput& in) const { return nullSpaceTorque(in); }  // eq. (24)
  // The torque of the built-in strategy `name` at this tick (made at its first call; the latching
  // ones, reflex and stop, remember what they saw since).
  Vec7 builtin(const std::string& name, const ControlInput& in);

 private:
  template <class Convert>
  auto callPython(const pybind11::object& fn, const char* what, const ControlInput& in, Convert convert) const;
  pybind11::object obj_, torque_fn_, mode_fn_, tick_obj_;
  Tick* tick_ = nullptr;
  ControlConfig control_;
  std::map<std::string, std::unique_ptr<Strategy>> builtins_;
  std::shared_ptr<ErrorSlot> slot_;
};

// The factory that puts a PythonStrategy of `strategy` in each run's place (runScenario's
// `strategy`), its errors into `slot`. TypeError when `strategy` has no callable torque. Once the
// slot holds an error, later runs fail at once (run_batch's cases after the one that raised).
StrategyFactory pythonStrategyFactory(const pybind11::object& strategy, std::shared_ptr<ErrorSlot> slot);

// Mode from a Python value: an int 0..4 or a name of model/mode.h; ValueError otherwise.
Mode modeOf(const pybind11::handle& v);

void bindTick(pybind11::module_& m);  // py_tick.cpp

}  // namespace lwr::pyapi
