// The Python strategy (python/py_strategy.h) and lwrcollision.run: a scenario
// run by runScenario (experiments/sim/runner.h) with the GIL released, with
// the scenario's C++ strategy or a Python object's torque(tick).
#include "python/py_strategy.h"

#include <pybind11/stl.h>

#include <exception>
#include <stdexcept>
#include <vector>

#include "experiments/sim/runner.h"
#include "model/mode.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lwr::pyapi {

const ControlInput& Tick::input() const {
  if (!in) throw std::runtime_error("Tick: used outside the strategy's torque(tick) or mode(tick) call");
  return *in;
}

PythonStrategy::PythonStrategy(py::object obj, const Scenario& sc, const CartesianInverseDynamics& task,
                               std::shared_ptr<ErrorSlot> slot)
    : Strategy(task, sc.strategy, sc.control.K_V0), control_(sc.control), slot_(std::move(slot)) {
  py::gil_scoped_acquire gil;
  obj_ = std::move(obj);
  torque_fn_ = obj_.attr("torque");
  if (py::hasattr(obj_, "mode")) mode_fn_ = obj_.attr("mode");
  tick_obj_ = py::cast(Tick{this, nullptr});
  tick_ = &tick_obj_.cast<Tick&>();
}

PythonStrategy::~PythonStrategy() {
  py::gil_scoped_acquire gil;  // the run ends with the GIL released
  tick_ = nullptr;
  tick_obj_ = py::object();
  mode_fn_ = py::object();
  torque_fn_ = py::object();
  obj_ = py::object();
}

Mode modeOf(const py::handle& v) {
  if (py::isinstance<py::str>(v)) {
    const std::string name = v.cast<std::string>();
    for (std::size_t i = 0; i < kModeNames.size(); ++i)
      if (name == kModeNames[i]) return static_cast<Mode>(i);
    throw py::value_error("mode(): '" + name + "' is not a mode; allowed: tracking, reacting, relaxed, aborted, stopped");
  }
  const long m = v.cast<long>();
  if (m < 0 || m >= static_cast<long>(kModeNames.size()))
    throw py::value_error("mode(): " + std::to_string(m) + " is out of range; allowed: 0..4 (model/mode.h)");
  return static_cast<Mode>(m);
}

// fn(tick) converted by `convert`; any error is kept in the slot and ends the run (run() raises
// it again as itself). The tick is valid only during the call.
template <class Convert>
auto PythonStrategy::callPython(const pybind11::object& fn, const char* what, const ControlInput& in,
                                Convert convert) const {
  tick_->in = &in;
  try {
    auto value = convert(fn(tick_obj_));
    tick_->in = nullptr;
    return value;
  } catch (py::builtin_exception& e) {
    e.set_error();
    slot_->error = py::error_already_set();
  } catch (py::error_already_set& e) {
    slot_->error = std::move(e);
  }
  tick_->in = nullptr;
  throw std::runtime_error(std::string("Python strategy: ") + what + " raised an exception at t = " +
                           std::to_string(in.t_s) + " s");
}

// obj.torque(tick) as 7 finite values.
Vec7 PythonStrategy::torque(const ControlInput& in) {
  py::gil_scoped_acquire gil;
  return callPython(torque_fn_, "torque(tick)", in, [](const py::object& v) { return toVec7(v, "torque(tick)"); });
}

Mode PythonStrategy::mode(const ControlInput& in) const {
  if (!mode_fn_) return in.monitorMode();
  py::gil_scoped_acquire gil;
  return callPython(mode_fn_, "mode(tick)", in, [](const py::object& v) { return modeOf(v); });
}

Vec7 PythonStrategy::builtin(const std::string& name, const ControlInput& in) {
  auto it = builtins_.find(name);
  if (it == builtins_.end()) {
    StrategyConfig c = config_;
    c.kind = name;
    std::unique_ptr<Strategy> s;
    try {
      s = makeStrategy(c, control_, controller_);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
    it = builtins_.emplace(name, std::move(s)).first;
  }
  return it->second->torque(in);
}

StrategyFactory pythonStrategyFactory(const py::object& strategy, std::shared_ptr<ErrorSlot> slot) {
  if (!py::hasattr(strategy, "torque") || !PyCallable_Check(strategy.attr("torque").ptr()))
    throw py::type_error("strategy must have a method torque(tick) returning 7 joint torques (N*m)");
  return [strategy, slot](const Scenario& s, const CartesianInverseDynamics& task) -> std::unique_ptr<Strategy> {
    py::gil_scoped_acquire gil;  // called with the GIL released: copying `strategy` needs it
    if (slot->error)
      throw std::runtime_error("Python strategy: not run: the strategy raised an exception in an earlier run");
    return std::make_unique<PythonStrategy>(strategy, s, task, slot);
  };
}

namespace {

// One run; a Python strategy's exception is raised again here, as itself.
RunResult runOne(const Scenario& sc, const py::object& strategy) {
  auto slot = std::make_shared<ErrorSlot>();
  StrategyFactory factory;
  if (!strategy.is_none()) factory = pythonStrategyFactory(strategy, slot);
  RunResult r;
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    try {
      r = runScenario(sc, factory);
    } catch (...) {
      failure = std::current_exception();
    }
  }
  if (slot->error) throw *slot->error;
  if (failure) std::rethrow_exception(failure);
  return r;
}

}  // namespace

void bindRun(py::module_& m) {
  bindTick(m);
  m.def(
      "run",
      [](const py::object& what, const py::object& strategy) -> py::object {
        if (py::isinstance<Scenario>(what)) return py::cast(runOne(what.cast<const Scenario&>(), strategy));
        py::list out;
        for (const py::handle s : what) out.append(runOne(s.cast<const Scenario&>(), strategy));
        return out;
      },
      py::arg("scenario"), py::arg("strategy") = py::none(),
      "Runs a Scenario (or each of a list) as lwr-sim does: start checks (ValueError with the program's "
      "message), simulation (the GIL released), metrics and warnings; returns a Result (or a list).\n"
      "strategy: an object with torque(tick) -> 7 torques (N*m), called at every controller tick instead of "
      "the scenario's strategy (optionally mode(tick) -> a mode name or value to record); the command is "
      "saturated and recorded as a C++ strategy's. An exception it raises ends the run and is raised here.");
}

}  // namespace lwr::pyapi
