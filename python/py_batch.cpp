// lwrcollision.run_batch's compiled part (docs/python.md, "Batches"): a grid (a
// grid file, a dict written as one, or a list of scenarios) run by runBatch,
// lwr-batch's runner (experiments/batch/batch_runner.h), with the GIL released,
// into the file lwr-batch writes; /summary and /parameters read back as NumPy
// structured arrays.
#include <pybind11/stl.h>

#include <exception>
#include <memory>
#include <string>
#include <thread>

#include "analysis/hdf5_reader.h"
#include "experiments/batch/batch_runner.h"
#include "experiments/scenario/options.h"
#include "python/bindings.h"
#include "python/py_batch.h"
#include "python/py_strategy.h"

namespace py = pybind11;

namespace lwr::pyapi {
namespace {

// An INI path (as lwr-batch --grid FILE), a dict (gridText) or a list of Scenario objects.
Grid gridOf(const py::object& grid) {
  if (py::isinstance<py::dict>(grid)) return parseGridText(gridText(grid.cast<py::dict>()), "grid", "");
  if (py::isinstance<py::str>(grid) || py::hasattr(grid, "__fspath__"))
    return loadGridFile(py::str(py::module_::import("os").attr("fspath")(grid)).cast<std::string>());
  if (py::isinstance<py::sequence>(grid)) return scenarioGrid(grid.cast<py::sequence>());
  throw py::type_error("run_batch: the grid is an INI file's path, a dict of options or a list of Scenario objects; got " +
                       py::repr(grid).cast<std::string>());
}

SaveMode saveMode(const std::string& save) {
  if (save == "summary") return SaveMode::Summary;
  if (save == "series") return SaveMode::Series;
  if (save == "auto") return SaveMode::Auto;
  throw OptionError("save: '" + save + "' is not allowed; allowed: summary, series, auto");
}

py::dict reportDict(const BatchReport& r) {
  py::dict d;
  d["cases"] = r.cases;
  d["ran"] = r.ran;
  d["reused"] = r.reused;
  d["failed"] = r.failed;
  d["warned"] = r.warned;
  d["warnings"] = r.warnings;
  d["jobs"] = r.jobs;
  d["wall_s"] = r.wall_s;
  d["parts_kept"] = r.parts_kept;
  return d;
}

// The batch, with the GIL released; a Python strategy's exception is raised again here.
py::dict runGrid(const py::object& grid_spec, const std::string& output, int jobs, const std::string& save,
                 const py::object& strategy, bool resume, bool keep_parts, const std::string& command_line) {
  const Grid grid = gridOf(grid_spec);
  BatchOptions options;
  options.output = output;
  options.save = saveMode(save);
  options.resume = resume;
  options.keep_parts = keep_parts;
  options.command_line = command_line;
  if (jobs < 0) throw OptionError("jobs: " + std::to_string(jobs) + " is out of range; allowed: >= 1, or None");
  auto slot = std::make_shared<ErrorSlot>();
  if (!strategy.is_none()) {
    if (jobs > 1)
      throw OptionError("jobs: " + std::to_string(jobs) +
                        " with a Python strategy; allowed: 1 (a Python strategy runs one case at a time: every "
                        "tick of every case calls it under the GIL)");
    jobs = 1;
    options.strategy = pythonStrategyFactory(strategy, slot);
  }
  options.jobs = static_cast<unsigned>(jobs);  // 0: every core
  BatchReport report;
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    try {
      report = runBatch(grid, options);
    } catch (...) {
      failure = std::current_exception();
    }
  }
  if (slot->error) throw *slot->error;
  if (failure) std::rethrow_exception(failure);
  return reportDict(report);
}

// /parameters as a NumPy structured array: name, then every field as in the file (float64,
// float64 arrays of their length, strings as Python str).
py::object parametersArray(const H5AttributeTable& t) {
  py::module_ np = py::module_::import("numpy");
  py::list dtype;
  dtype.append(py::make_tuple("name", "O"));
  for (const H5AttributeTable::Field& f : t.fields) {
    if (f.is_string) dtype.append(py::make_tuple(f.name, "O"));
    else if (f.is_array) dtype.append(py::make_tuple(f.name, "f8", py::make_tuple(f.length)));
    else dtype.append(py::make_tuple(f.name, "f8"));
  }
  const std::size_t n = t.names.size();
  py::object out = np.attr("zeros")(n, py::arg("dtype") = dtype);
  out.attr("__setitem__")("name", np.attr("array")(py::cast(t.names), py::arg("dtype") = "O"));
  for (const H5AttributeTable::Field& f : t.fields) {
    py::object column;
    if (f.is_string) {
      column = np.attr("array")(py::cast(f.strings), py::arg("dtype") = "O");
    } else {
      py::array_t<double> a(f.is_array ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(f.length)}
                                       : std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)});
      std::copy(f.numbers.begin(), f.numbers.end(), a.mutable_data());
      column = a;
    }
    out.attr("__setitem__")(f.name, column);
  }
  return out;
}

py::dict readTables(const std::string& path) {
  requireRegularFile("read", path);
  py::dict d;
  d["summary"] = summaryArray(readSummary(path));
  const auto parameters = readAttributeTable(path, "parameters");
  d["parameters"] = parameters ? parametersArray(*parameters) : py::object(py::none());
  py::dict root;
  for (const auto& [k, v] : readRootAttributes(path)) root[py::str(k)] = v;
  d["attributes"] = root;
  return d;
}

}  // namespace

void bindBatch(py::module_& m) {
  m.def("_grid_text", &gridText, py::arg("grid"),
        "The grid file text (docs/batch.md) of a dict of options, as run_batch writes it (see grid_text()).");
  m.def("_run_batch", &runGrid, py::arg("grid"), py::arg("output"), py::arg("jobs"), py::arg("save"),
        py::arg("strategy"), py::arg("resume"), py::arg("keep_parts"), py::arg("command_line"),
        "lwr-batch's runner on a grid into `output` (see run_batch()); returns the batch's counts.");
  m.def("_read_tables", &readTables, py::arg("path"),
        "/summary and /parameters of a file as NumPy structured arrays, and its root string attributes.");
  m.def("_cores", [] { return std::max(1u, std::thread::hardware_concurrency()); },
        "The number of cores (run_batch's default jobs).");
}

}  // namespace lwr::pyapi
