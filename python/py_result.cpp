// lwrcollision.Result (one run: the record of analysis/run_record.h as NumPy
// arrays named as the HDF5 datasets, its metrics, events, warnings and status),
// save (the writer lwr-sim uses) and read (the reader of analysis/hdf5_reader.h,
// back into the same Result objects).
#include <pybind11/stl.h>

#include <algorithm>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "analysis/hdf5_reader.h"
#include "analysis/run_result.h"
#include "experiments/io/hdf5_writer.h"
#include "experiments/scenario/options.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace lwr::pyapi {
namespace {

// The field's rows as one array [N, row dims...], float64 or int32 as in the file.
py::object fieldArray(const RunResult& r, const std::string& name) {
  py::object out;
  forEachRecordField(
      [&](const RecordField& f, const auto& rows) {
        if (name != f.name) return;
        using E = RecordElement<typename std::decay_t<decltype(rows)>::value_type>;
        std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows.size())};
        for (std::size_t i = 0; i < E::kRank; ++i) shape.push_back(static_cast<py::ssize_t>(E::kDims[i]));
        py::array_t<typename E::Scalar> a(shape);
        const std::size_t n = f.rowSize();
        for (std::size_t k = 0; k < rows.size(); ++k) std::copy_n(E::scalars(rows[k]), n, a.mutable_data() + k * n);
        out = std::move(a);
      },
      r);
  if (!out) throw py::key_error("'" + name + "' is not a recorded field (docs/schema.md, per-tick datasets)");
  return out;
}

// The fields the file has for this run: all but the sensor fields of a run without sensors.
std::vector<std::string> presentFields(const RunResult& r) {
  std::vector<std::string> names;
  forEachRecordField(
      [&](const RecordField& f, const auto& rows) {
        if (f.presence == Presence::Always || !rows.empty()) names.emplace_back(f.name);
      },
      r);
  return names;
}

// One dataset of a file into the field of the same name (int32 fields exact through double).
void setField(RunResult& r, const std::string& name, const H5Array& a) {
  forEachRecordField(
      [&](const RecordField& f, auto& rows) {
        if (name != f.name) return;
        using T = typename std::decay_t<decltype(rows)>::value_type;
        using E = RecordElement<T>;
        const std::size_t n = f.rowSize(), count = a.shape.empty() ? 0 : a.shape[0];
        rows.assign(count, E::zero());
        for (std::size_t k = 0; k < count; ++k) {
          auto* dst = const_cast<typename E::Scalar*>(E::scalars(rows[k]));
          for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<typename E::Scalar>(a.values[k * n + i]);
        }
      },
      r);
}

py::object attributeObject(const AttributeValue& v) {
  if (const double* d = std::get_if<double>(&v)) return py::float_(*d);
  if (const std::string* s = std::get_if<std::string>(&v)) return py::str(*s);
  const auto& vec = std::get<std::vector<double>>(v);
  return py::array_t<double>(static_cast<py::ssize_t>(vec.size()), vec.data());
}

std::string textMetric(const RunResult& r, const std::string& name) {
  for (const auto& [k, v] : r.text_metrics)
    if (k == name) return v;
  return "";
}

std::vector<std::string> warningsOf(const RunResult& r) {
  std::vector<std::string> out;
  const std::string w = textMetric(r, "warnings");
  std::size_t start = 0;
  while (!w.empty() && start <= w.size()) {
    const std::size_t end = std::min(w.find('\n', start), w.size());
    out.push_back(w.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// The events table as a NumPy structured array (t, kind, index, value), as the file's compound table.
py::object eventsArray(const std::vector<RunEvent>& events) {
  py::module_ np = py::module_::import("numpy");
  py::list rows;
  for (const RunEvent& e : events) rows.append(py::make_tuple(e.t_s, e.kind, e.index, e.value));
  py::list dtype;
  dtype.append(py::make_tuple("t", "f8"));
  dtype.append(py::make_tuple("kind", "U32"));
  dtype.append(py::make_tuple("index", "i4"));
  dtype.append(py::make_tuple("value", "f8"));
  return np.attr("array")(rows, py::arg("dtype") = dtype);
}

}  // namespace

py::object summaryArray(const H5Summary& s) {
  py::module_ np = py::module_::import("numpy");
  py::list dtype;
  dtype.append(py::make_tuple("name", "O"));
  for (const std::string& p : s.parameter_names) dtype.append(py::make_tuple(p, "f8"));
  dtype.append(py::make_tuple("status", "O"));
  for (const std::string& m : s.metric_names) dtype.append(py::make_tuple(m, "f8"));
  for (const std::string& m : s.text_metric_names) dtype.append(py::make_tuple(m, "O"));
  py::list rows;
  for (const H5SummaryRow& row : s.rows) {
    py::list cells;
    cells.append(row.name);
    for (double v : row.parameters) cells.append(v);
    cells.append(row.status.text());
    for (double v : row.metrics) cells.append(v);
    for (const std::string& v : row.text_metrics) cells.append(v);
    rows.append(py::tuple(cells));
  }
  return np.attr("array")(rows, py::arg("dtype") = dtype);
}

namespace {

// A stored run back into a RunResult: `status`, the metrics and text metrics (the /summary's
// columns), the parameters (every other attribute: the options in table order, then the rest),
// the per-tick datasets, the events and the model files the run names.
RunResult storedRun(const std::string& path, const std::string& name, const H5Summary& summary,
                    const std::vector<ModelFileUse>& files) {
  H5RunData d = readRun(path, name);
  RunResult r;
  r.name = name;
  const std::set<std::string> metric_names(summary.metric_names.begin(), summary.metric_names.end());
  const std::set<std::string> text_names(summary.text_metric_names.begin(), summary.text_metric_names.end());
  for (const std::string& m : summary.metric_names)
    if (auto it = d.attributes.find(m); it != d.attributes.end() && std::holds_alternative<double>(it->second))
      r.metrics.emplace_back(m, std::get<double>(it->second));
  for (const std::string& m : summary.text_metric_names)
    if (auto it = d.attributes.find(m); it != d.attributes.end() && std::holds_alternative<std::string>(it->second))
      r.text_metrics.emplace_back(m, std::get<std::string>(it->second));
  if (auto it = d.attributes.find("status"); it != d.attributes.end() && std::holds_alternative<std::string>(it->second))
    r.status = RunStatus::parse(std::get<std::string>(it->second));
  std::set<std::string> taken(metric_names);
  taken.insert(text_names.begin(), text_names.end());
  taken.insert("status");
  for (const OptionSpec& spec : optionTable())
    if (auto it = d.attributes.find(spec.name); it != d.attributes.end() && taken.insert(spec.name).second)
      r.parameters.emplace_back(spec.name, it->second);
  for (const auto& [k, v] : d.attributes)
    if (taken.insert(k).second) r.parameters.emplace_back(k, v);
  for (const auto& [k, a] : d.datasets) setField(r, k, a);
  r.events = std::move(d.events);
  for (const char* key : {"model.file_sha256", "model.controller_file_sha256"})
    if (auto it = d.attributes.find(key); it != d.attributes.end() && std::holds_alternative<std::string>(it->second))
      for (const ModelFileUse& f : files)
        if (f.sha256 == std::get<std::string>(it->second)) r.model_files.push_back(f);
  return r;
}

py::dict readFile(const std::string& path) {
  requireRegularFile("read", path);
  const H5Summary summary = readSummary(path);
  const std::vector<ModelFileUse> files = readModelFiles(path);
  py::list runs;
  for (const std::string& name : listRuns(path)) runs.append(storedRun(path, name, summary, files));
  py::dict root;
  for (const auto& [k, v] : readRootAttributes(path)) root[py::str(k)] = v;
  py::dict out;
  out["runs"] = runs;
  out["summary"] = summaryArray(summary);
  out["attributes"] = root;
  return out;
}

void saveRuns(const py::object& results, const std::string& path, const py::object& command_line) {
  std::vector<RunResult> runs;
  if (py::isinstance<RunResult>(results))
    runs.push_back(results.cast<RunResult>());
  else
    for (const py::handle r : results) runs.push_back(r.cast<RunResult>());
  std::string cmd;
  if (command_line.is_none()) {
    for (const py::handle a : py::module_::import("sys").attr("argv")) cmd += (cmd.empty() ? "" : " ") + py::str(a).cast<std::string>();
    cmd = "python3 " + cmd;
  } else {
    cmd = command_line.cast<std::string>();
  }
  writeRunsToHdf5(path, runs, FileInfo{cmd, ""}, {});
}

template <class Pairs>
py::dict pairsDict(const Pairs& pairs) {
  py::dict d;
  for (const auto& [k, v] : pairs) d[py::str(k)] = v;
  return d;
}

}  // namespace

void bindResult(py::module_& m) {
  py::class_<RunResult> c(m, "Result",
                          "One run: every recorded per-tick field as a NumPy array named as its HDF5 dataset "
                          "(docs/schema.md; result.q or result['q'], rows = controller ticks, columns = joints "
                          "1..7), its metrics, text metrics, warnings, events, parameters and status.");
  c.def_property_readonly("name", [](const RunResult& r) { return r.name; }, "The run's name (/runs/<name>).")
      .def_property_readonly("status", [](const RunResult& r) { return r.status.text(); },
                             "'ok' or 'failed: <reason>' (docs/design.md sec. 3).")
      .def_property_readonly("ok", [](const RunResult& r) { return r.status.ok(); }, "Whether the status is ok.")
      .def_property_readonly("num_ticks", &RunResult::numTicks, "Rows of the per-tick fields.")
      .def_property_readonly("fields", &presentFields, "The names of the per-tick fields this run has.")
      .def("__getitem__", &fieldArray, py::arg("field"), "One per-tick field by its dataset name.")
      .def_property_readonly("metrics", [](const RunResult& r) { return pairsDict(r.metrics); },
                             "Every metric (docs/schema.md), NaN where not applicable.")
      .def_property_readonly("text_metrics", [](const RunResult& r) { return pairsDict(r.text_metrics); },
                             "The text metrics (links_hit, warnings).")
      .def_property_readonly("warnings", &warningsOf, "The run's warnings, one string each (docs/design.md sec. 12).")
      .def_property_readonly("events", [](const RunResult& r) { return eventsArray(r.events); },
                             "The events table: t (s), kind, index (link or joint 1..7, 0 none), value.")
      .def_property_readonly("parameters",
                             [](const RunResult& r) {
                               py::dict d;
                               for (const auto& [k, v] : r.parameters) d[py::str(k)] = attributeObject(v);
                               return d;
                             },
                             "Every run attribute that is not a metric: the options, the model files' SHA-256.")
      .def("__repr__", [](const RunResult& r) {
        return "<lwrcollision.Result '" + r.name + "' " + std::to_string(r.numTicks()) + " ticks, " + r.status.text() + ">";
      });
  for (const RecordField& f : kRecordFields) {
    const std::string name = f.name;
    c.def_property_readonly(f.name, [name](const RunResult& r) { return fieldArray(r, name); },
                            (std::string(f.description) + " [" + f.unit + "]").c_str());
  }
  m.def("save", &saveRuns, py::arg("results"), py::arg("path"), py::arg("command_line") = py::none(),
        "Writes one Result or a list of them to the HDF5 file `path` as lwr-sim writes its file (docs/schema.md; "
        "written under a temporary name and renamed). command_line: the root attribute (default: python3 and "
        "sys.argv).");
  m.def("_read", &readFile, py::arg("path"), "The runs, /summary and root attributes of a file (see read()).");
}

}  // namespace lwr::pyapi
