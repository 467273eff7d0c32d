// lwrcollision.Tick: what a Python strategy's torque(tick) sees, the same as a
// C++ strategy (strategies/strategy.h): the measured state, the residual and
// the monitor, the controller model's terms at (q, qd), the task of
// strategies/cartesian_controller.h, the gains; and as helpers the torques of
// eqs. (20), (24), the null-space projector (eqs. 17-19) and the built-in
// strategies. Arrays are copies; the tick is valid only during the call.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>

#include "model/mode.h"
#include "python/bindings.h"
#include "python/py_strategy.h"
#include "strategies/null_space.h"

namespace py = pybind11;

namespace lwr::pyapi {
namespace {

TaskSpace taskOf(const std::string& task) {
  if (task == "full") return TaskSpace::Full;
  if (task == "position") return TaskSpace::PositionOnly;
  throw py::value_error("task: '" + task + "' is not allowed; allowed: full, position");
}

NullProjector projectorOf(const Tick& t, const py::object& kind) {
  if (kind.is_none()) return t.owner->projector();
  const std::string k = kind.cast<std::string>();
  if (k == "dynamic") return NullProjector::Dynamic;
  if (k == "pinv") return NullProjector::PseudoInverse;
  throw py::value_error("projector: '" + k + "' is not allowed; allowed: dynamic, pinv");
}

// N of eqs. (17)-(19) for the full (m = 6) or position-only (m = 3) task's analytical Jacobian.
Mat7 projectorMatrix(const Tick& t, const std::string& task, const py::object& kind) {
  const Mat6x7& J = t.owner->task().analyticalJacobian();
  const Mat7& M = t.input().terms.M;
  const bool full = taskOf(task) == TaskSpace::Full;
  if (projectorOf(t, kind) == NullProjector::Dynamic)
    return full ? dynamicallyConsistentProjector<6>(M, J) : dynamicallyConsistentProjector<3>(M, J.topRows<3>());
  return full ? pseudoinverseProjector<6>(J) : pseudoinverseProjector<3>(J.topRows<3>());
}

template <class F>
auto getter(F f) {
  return [f](const Tick& t) { return f(t.input(), t); };
}

void bindState(py::class_<Tick>& c) {
  c.def_property_readonly("t", getter([](const ControlInput& in, const Tick&) { return in.t_s; }), "Time t_k (s).")
      .def_property_readonly("q", getter([](const ControlInput& in, const Tick&) { return Vec7(in.q); }),
                             "Measured joint positions (rad).")
      .def_property_readonly("qd", getter([](const ControlInput& in, const Tick&) { return Vec7(in.qd); }),
                             "Measured joint velocities (rad/s).")
      .def_property_readonly("r", getter([](const ControlInput& in, const Tick&) { return Vec7(in.r); }),
                             "Momentum residual, eq. (7) (N*m).")
      .def_property_readonly("mode", getter([](const ControlInput& in, const Tick&) { return int(in.monitor.mode()); }),
                             "The monitor's mode: 0 tracking, 1 reacting, 2 relaxed, 3 aborted, 4 stopped.")
      .def_property_readonly("mode_name",
                             getter([](const ControlInput& in, const Tick&) { return std::string(modeName(in.monitor.mode())); }),
                             "The monitor's mode by name.")
      .def_property_readonly("CD", getter([](const ControlInput& in, const Tick&) { return in.monitor.CD(); }),
                             "Collision detection index, eq. (23) (unfiltered).")
      .def_property_readonly("r_CD", getter([](const ControlInput& in, const Tick&) { return in.monitor.rCD(); }),
                             "max_j |r_j|, eq. (25) (N*m).")
      .def_property_readonly("detecting", getter([](const ControlInput& in, const Tick&) { return in.detecting(); }),
                             "CD > 1 after spike rejection: the detection test the strategies use (false for a "
                             "contact classified intentional under strategy.react_to accidental).")
      .def_property_readonly("detected", getter([](const ControlInput& in, const Tick&) { return in.monitor.detected(); }),
                             "detecting at least once so far.")
      .def_property_readonly("r_low", getter([](const ControlInput& in, const Tick&) { return Vec7(in.monitor.thresholds()); }),
                             "The detection thresholds of this tick (N*m).");
}

void bindModelTerms(py::class_<Tick>& c) {
  c.def_property_readonly("M", getter([](const ControlInput& in, const Tick&) { return Mat7(in.terms.M); }),
                          "M(q) of the controller's model, rotors included (kg*m^2).")
      .def_property_readonly("g", getter([](const ControlInput& in, const Tick&) { return Vec7(in.terms.g); }), "g(q) (N*m).")
      .def_property_readonly("C_qd", getter([](const ControlInput& in, const Tick&) { return Vec7(in.terms.Cqd); }),
                             "C(q, qd) qd (N*m).")
      .def_property_readonly("CT_qd", getter([](const ControlInput& in, const Tick&) { return Vec7(in.terms.CTqd); }),
                             "C^T(q, qd) qd (N*m).")
      .def_property_readonly("J", getter([](const ControlInput& in, const Tick&) { return Mat6x7(in.terms.J); }),
                             "Geometric flange Jacobian (6x7, world frame).")
      .def_property_readonly("Jdot_qd", getter([](const ControlInput& in, const Tick&) { return Vec6(in.terms.Jdot_qd); }),
                             "Jdot qd of the geometric Jacobian (6).")
      .def_property_readonly("x", getter([](const ControlInput&, const Tick& t) { return Vec6(t.owner->task().x()); }),
                             "Task pose: flange position (m) and ZYX angles of R R0^T (rad).")
      .def_property_readonly("x_d", getter([](const ControlInput&, const Tick& t) { return Vec6(t.owner->task().xDesired()); }),
                             "Desired task pose.")
      .def_property_readonly("xdd_d", getter([](const ControlInput&, const Tick& t) { return Vec6(t.owner->task().xddDesired()); }),
                             "Desired task acceleration (eq. 21).")
      .def_property_readonly("e", getter([](const ControlInput&, const Tick& t) { return Vec6(t.owner->task().error()); }),
                             "Task error x_d - x.")
      .def_property_readonly("e_dot", getter([](const ControlInput&, const Tick& t) { return Vec6(t.owner->task().errorRate()); }),
                             "Task error rate.")
      .def_property_readonly("J_A", getter([](const ControlInput&, const Tick& t) { return Mat6x7(t.owner->task().analyticalJacobian()); }),
                             "Analytical Jacobian of the task (6x7), the one of eqs. (18)-(21).")
      .def_property_readonly("JA_dot_qd", getter([](const ControlInput&, const Tick& t) { return Vec6(t.owner->task().analyticalJdotQd()); }),
                             "Jdot_A qd (6), eq. (21).");
}

void bindGains(py::class_<Tick>& c) {
  c.def_property_readonly("Kp", getter([](const ControlInput&, const Tick& t) { return t.owner->task().Kp(); }),
                          "Task stiffness control.Kp (1/s^2).")
      .def_property_readonly("Kd", getter([](const ControlInput&, const Tick& t) { return t.owner->task().Kd(); }),
                             "Task damping control.Kd (1/s).")
      .def_property_readonly("K_V0", getter([](const ControlInput&, const Tick& t) { return Vec7(t.owner->dampingGains()); }),
                             "Null-space damping control.K_V0 (N*m*s/rad), eq. (24).")
      .def_property_readonly("K_R0", getter([](const ControlInput&, const Tick& t) { return Vec7(t.owner->config().K_R0); }),
                             "strategy.K_R0, eq. (24).")
      .def_property_readonly("K_R", getter([](const ControlInput&, const Tick& t) { return Vec7(t.owner->config().K_R); }),
                             "strategy.K_R, eqs. (9), (26).")
      .def_property_readonly("K_V", getter([](const ControlInput&, const Tick& t) { return Vec7(t.owner->config().K_V); }),
                             "strategy.K_V, eq. (26).")
      .def_property_readonly("K_V_reflex",
                             getter([](const ControlInput&, const Tick& t) { return Vec7(t.owner->config().K_V_reflex); }),
                             "strategy.K_V_reflex (reflex's damping).");
}

void bindHelpers(py::class_<Tick>& c) {
  c.def("damping_torque", [](const Tick& t) { return t.owner->damping(t.input()); },
        "tau0 = -K_V0 qd (plus strategy.excitation): eq. (24) without a collision.")
      .def("null_space_torque", [](const Tick& t) { return t.owner->nullSpace(t.input()); },
           "Eq. (24): tau0 = K_R0 r - K_V0 qd while detecting, else -K_V0 qd.")
      .def("task_torque",
           [](const Tick& t, const py::object& tau0, const std::string& task, const py::object& projector) {
             return t.owner->task().torque(t.input().terms, toVec7(tau0, "tau0"), taskOf(task), projectorOf(t, projector));
           },
           py::arg("tau0"), py::arg("task") = "full", py::arg("projector") = py::none(),
           "Eq. (20): J^T F_cart + g + N tau0 on the full ('full') or position-only ('position') task; projector "
           "'dynamic' or 'pinv' (default strategy.null_projector).")
      .def("projector", &projectorMatrix, py::arg("task") = "full", py::arg("kind") = py::none(),
           "The null-space projector N (7x7) of eqs. (17)-(19) ('dynamic': I - J^T H_M) or I - J# J ('pinv').")
      .def("strategy_torque", [](Tick& t, const std::string& name) { return t.owner->builtin(name, t.input()); },
           py::arg("name"),
           "The torque the built-in strategy none, reflex, nullspace, relax, stop or retract would command now (reflex and "
           "stop latch from the first tick they are asked).");
}

}  // namespace

void bindTick(py::module_& m) {
  py::class_<Tick> c(m, "Tick",
                     "What a Python strategy's torque(tick) sees at one controller tick, as a C++ strategy does "
                     "(strategies/strategy.h); valid only during that call.");
  bindState(c);
  bindModelTerms(c);
  bindGains(c);
  bindHelpers(c);
}

}  // namespace lwr::pyapi
