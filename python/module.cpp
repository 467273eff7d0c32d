// The Python module lwrcollision's compiled part, _lwrcollision (docs/python.md).
// Bad input (lwr::InputError: an option, a model file, a start check) is a
// ValueError with the message the programs print; every other C++ exception a
// RuntimeError (pybind11's default translation), never a crash.
#include <pybind11/pybind11.h>

#include "model/input_error.h"
#include "python/bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_lwrcollision, m) {
  m.doc() =
      "lwrcollision: scenarios, runs, results and the controller model of lwr-collision "
      "(De Luca & Ferrajoli, IROS 2008) from Python. SI units; arrays index joints 0..6 for "
      "joints 1..7. docs/python.md.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const lwr::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  lwr::pyapi::bindScenario(m);
  lwr::pyapi::bindResult(m);
  lwr::pyapi::bindModel(m);
  lwr::pyapi::bindRun(m);
  lwr::pyapi::bindBatch(m);
}
