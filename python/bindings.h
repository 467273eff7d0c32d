#pragma once
// The parts of the Python module lwrcollision (docs/python.md): each binds its
// classes and functions into the module; module.cpp calls them in order.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "experiments/scenario/scenario.h"
#include "model/types.h"

namespace lwr {
struct H5Summary;
}

namespace lwr::pyapi {

void bindScenario(pybind11::module_& m);  // py_scenario.cpp: Scenario, paper_tests
void bindResult(pybind11::module_& m);    // py_result.cpp: Result, save, read
void bindModel(pybind11::module_& m);     // py_model.cpp: Model (the Eigen kernels)
void bindRun(pybind11::module_& m);       // py_strategy.cpp: Tick, run (with a Python strategy)
void bindBatch(pybind11::module_& m);     // py_batch.cpp: _run_batch, _grid_text, _read_tables

// The keyword options (nested dicts flattened to dotted names) applied to `s` through the
// command-line parser, then validated: OptionError (ValueError) with the command line's message.
void applyOverrides(Scenario& s, const pybind11::dict& overrides);

// /summary as a NumPy structured array: name, the parameters, status, the metrics, the text metrics
// (py_result.cpp).
pybind11::object summaryArray(const H5Summary& s);

// A NumPy array of 7 finite values (joints 1..7) as a Vec7; ValueError naming `what` otherwise.
Vec7 toVec7(const pybind11::handle& values, const std::string& what);

}  // namespace lwr::pyapi
