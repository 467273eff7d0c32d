#include "experiments/io/hdf5_writer.h"

#include "analysis/hdf5_handle.h"

// The HDF5 C API with a small RAII handle: it gives return codes instead of
// the C++ API's non-std exceptions, and creation-order properties that the
// 1.10 C++ API cannot pass to createGroup.
#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "analysis/hdf5_reader.h"
#include "experiments/io/atomic_file.h"
#include "lwr_version.h"

namespace lwr {
namespace {

constexpr hsize_t kChunkRows = 1024;  // 1024 × 7 × 3 float64 = 168 KiB, under the 1 MiB chunk cache
constexpr unsigned kDeflateLevel = 4;
// Fixed-length string fields are at least this wide (bytes, NUL included) so
// that files of similar runs share one table layout; longer values widen the
// field instead of being truncated.
constexpr std::size_t kMinNameWidth = 64;
constexpr std::size_t kMinKindWidth = 32;
constexpr const char* kSchemaVersion = "1";

static_assert(sizeof(int) == 4, "contact_link, mode and event indices are stored as int32");

// ---------------------------------------------------------------------------
// HDF5 plumbing.

using h5::check;
using h5::ErrorCapture;
using h5::Handle;

Handle copyType(hid_t predefined) { return Handle(H5Tcopy(predefined), H5Tclose, "H5Tcopy failed"); }

// Strings are UTF-8: the command line and failure reasons may hold any text.
Handle stringType(std::size_t width_or_variable) {
  Handle type = copyType(H5T_C_S1);
  check(H5Tset_size(type.id(), width_or_variable), "H5Tset_size failed");
  check(H5Tset_cset(type.id(), H5T_CSET_UTF8), "H5Tset_cset failed");
  if (width_or_variable != H5T_VARIABLE) check(H5Tset_strpad(type.id(), H5T_STR_NULLTERM), "H5Tset_strpad failed");
  return type;
}

Handle simpleSpace(const std::vector<hsize_t>& shape) {
  return Handle(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose,
                "H5Screate_simple failed");
}

// Tracking creation order lets readers (h5py, listRuns) list runs, datasets
// and parameters in the order written rather than alphabetically.
Handle createGroup(hid_t parent, const std::string& name) {
  const Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "H5Pcreate failed");
  const unsigned order = H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED;
  check(H5Pset_link_creation_order(gcpl.id(), order), "H5Pset_link_creation_order failed");
  check(H5Pset_attr_creation_order(gcpl.id(), order), "H5Pset_attr_creation_order failed");
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), H5Gclose,
                "cannot create group '" + name + "'");
}

void writeStringAttribute(hid_t loc, const std::string& name, const std::string& value) {
  const Handle type = stringType(H5T_VARIABLE);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate failed");
  const Handle attr(H5Acreate2(loc, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    "cannot create attribute '" + name + "'");
  const char* data = value.c_str();
  check(H5Awrite(attr.id(), type.id(), &data), "cannot write attribute '" + name + "'");
}

// A 1-D array of variable-length UTF-8 strings, shape (n,), n = 0 allowed.
void writeStringListAttribute(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  const Handle type = stringType(H5T_VARIABLE);
  const Handle space = simpleSpace({values.size()});
  const Handle attr(H5Acreate2(loc, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    "cannot create attribute '" + name + "'");
  std::vector<const char*> data;
  for (const std::string& v : values) data.push_back(v.c_str());
  if (!data.empty()) check(H5Awrite(attr.id(), type.id(), data.data()), "cannot write attribute '" + name + "'");
}

// shape {} is a scalar attribute, {n} a 1-D one (n = 0 allowed).
void writeDoubleAttribute(hid_t loc, const std::string& name, const std::vector<hsize_t>& shape,
                          const double* values) {
  const Handle space = shape.empty() ? Handle(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate failed") : simpleSpace(shape);
  const Handle attr(H5Acreate2(loc, name.c_str(), H5T_IEEE_F64LE, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    "cannot create attribute '" + name + "'");
  if (shape.empty() || shape[0] > 0) {
    check(H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, values), "cannot write attribute '" + name + "'");
  }
}

void writeAttribute(hid_t loc, const std::string& name, const AttributeValue& value) {
  if (const auto* d = std::get_if<double>(&value)) {
    writeDoubleAttribute(loc, name, {}, d);
  } else if (const auto* s = std::get_if<std::string>(&value)) {
    writeStringAttribute(loc, name, *s);
  } else {
    const auto& v = std::get<std::vector<double>>(value);
    writeDoubleAttribute(loc, name, {v.size()}, v.data());
  }
}

// Chunked with shuffle + deflate when there is at least one row. HDF5 needs
// chunk dimensions ≥ 1 and ≤ fixed dimensions, so an empty dataset stays
// contiguous (and costs nothing).
Handle datasetCreation(const std::vector<hsize_t>& shape) {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate failed");
  if (shape[0] == 0) return dcpl;
  std::vector<hsize_t> chunk = shape;
  chunk[0] = std::min(shape[0], kChunkRows);
  check(H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk failed");
  check(H5Pset_shuffle(dcpl.id()), "H5Pset_shuffle failed");  // before deflate: byte planes compress better
  check(H5Pset_deflate(dcpl.id(), kDeflateLevel), "H5Pset_deflate failed");
  return dcpl;
}

Handle createDataset(hid_t loc, const std::string& name, hid_t file_type, const std::vector<hsize_t>& shape) {
  const Handle space = simpleSpace(shape);
  const Handle dcpl = datasetCreation(shape);
  return Handle(H5Dcreate2(loc, name.c_str(), file_type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                H5Dclose, "cannot create dataset '" + name + "'");
}

// File (little-endian, fixed width) and memory types of a dataset element.
template <class T>
struct ElementType;
template <>
struct ElementType<double> {
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct ElementType<int> {
  static hid_t file() { return H5T_STD_I32LE; }
  static hid_t memory() { return H5T_NATIVE_INT; }
};

template <class T>
void writeDataset(hid_t group, const std::string& name, const std::vector<hsize_t>& shape,
                  const std::vector<T>& values, const char* unit, const char* description) {
  const Handle ds = createDataset(group, name, ElementType<T>::file(), shape);
  if (!values.empty()) {
    check(H5Dwrite(ds.id(), ElementType<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "cannot write dataset '" + name + "'");
  }
  writeStringAttribute(ds.id(), "unit", unit);
  writeStringAttribute(ds.id(), "description", description);
}

// ---------------------------------------------------------------------------
// Compound (table) datasets.

// A table built column by column (float64, int32, fixed-length string),
// packed in the order the columns are added.
class Table {
 public:
  explicit Table(std::size_t rows) : rows_(rows) {}

  void addDouble(const std::string& name, std::vector<double> values) {
    columns_.push_back({name, Kind::kDouble, sizeof(double), std::move(values), {}, {}});
  }
  void addInt(const std::string& name, std::vector<int> values) {
    columns_.push_back({name, Kind::kInt, sizeof(int), {}, std::move(values), {}});
  }
  // Width: the longest value plus its NUL, and at least min_width. Never truncates.
  void addString(const std::string& name, std::vector<std::string> values, std::size_t min_width) {
    std::size_t width = min_width;
    for (const std::string& v : values) width = std::max(width, v.size() + 1);
    columns_.push_back({name, Kind::kString, width, {}, {}, std::move(values)});
  }

  void write(hid_t loc, const std::string& name, const std::string& description) const {
    std::size_t row_size = 0;
    for (const Column& c : columns_) row_size += c.width;
    const Handle file_type(H5Tcreate(H5T_COMPOUND, row_size), H5Tclose, "H5Tcreate failed");
    const Handle memory_type(H5Tcreate(H5T_COMPOUND, row_size), H5Tclose, "H5Tcreate failed");
    std::size_t offset = 0;
    for (const Column& c : columns_) {
      check(H5Tinsert(file_type.id(), c.name.c_str(), offset, memberType(c, true).id()),
            "cannot add field '" + c.name + "'");
      check(H5Tinsert(memory_type.id(), c.name.c_str(), offset, memberType(c, false).id()),
            "cannot add field '" + c.name + "'");
      offset += c.width;
    }
    const std::vector<unsigned char> buffer = pack(row_size);
    const Handle ds = createDataset(loc, name, file_type.id(), {rows_});
    if (rows_ > 0) {
      check(H5Dwrite(ds.id(), memory_type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()),
            "cannot write dataset '" + name + "'");
    }
    writeStringAttribute(ds.id(), "description", description);
  }

 private:
  enum class Kind { kDouble, kInt, kString };
  struct Column {
    std::string name;
    Kind kind;
    std::size_t width;  // bytes in a row
    std::vector<double> doubles;
    std::vector<int> ints;
    std::vector<std::string> strings;
  };

  static Handle memberType(const Column& c, bool in_file) {
    switch (c.kind) {
      case Kind::kDouble: return copyType(in_file ? H5T_IEEE_F64LE : H5T_NATIVE_DOUBLE);
      case Kind::kInt: return copyType(in_file ? H5T_STD_I32LE : H5T_NATIVE_INT);
      case Kind::kString: break;
    }
    return stringType(c.width);
  }

  // Rows back to back; string fields NUL-padded to their width.
  std::vector<unsigned char> pack(std::size_t row_size) const {
    std::vector<unsigned char> buffer(rows_ * row_size, 0);
    std::size_t offset = 0;
    for (const Column& c : columns_) {
      for (std::size_t r = 0; r < rows_; ++r) {
        unsigned char* dst = buffer.data() + r * row_size + offset;
        switch (c.kind) {
          case Kind::kDouble: std::memcpy(dst, &c.doubles[r], sizeof(double)); break;
          case Kind::kInt: std::memcpy(dst, &c.ints[r], sizeof(int)); break;
          case Kind::kString: std::memcpy(dst, c.strings[r].data(), c.strings[r].size()); break;
        }
      }
      offset += c.width;
    }
    return buffer;
  }

  std::size_t rows_;
  std::vector<Column> columns_;
};

// ---------------------------------------------------------------------------
// Input validation: everything that would make HDF5 fail half-way is
// rejected before the temporary file exists.

[[noreturn]] void invalid(const std::string& message) {
  throw std::invalid_argument("writeRunsToHdf5: " + message);
}

void validateRunName(const std::string& name) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos) {
    invalid("invalid run name '" + name + "' (must be non-empty, not '.', and contain no '/' or NUL)");
  }
}

// Parameters, `status` and metrics are all attributes of the run group.
void validateAttributeNames(const RunResult& run) {
  std::set<std::string> seen{"status"};
  auto add = [&](const std::string& name) {
    if (name.empty()) invalid("run '" + run.name + "' has an empty parameter or metric name");
    if (!seen.insert(name).second) {
      invalid("run '" + run.name + "': attribute name '" + name + "' used twice (parameters, status, metrics)");
    }
  };
  for (const auto& p : run.parameters) add(p.first);
  for (const auto& m : run.metrics) add(m.first);
  for (const auto& m : run.text_metrics) add(m.first);
}

void validateTickCounts(const RunResult& run) {
  const std::size_t n = run.numTicks();
  const std::pair<const char*, std::size_t> sizes[] = {
      {"q", run.q.size()},
      {"qd", run.qd.size()},
      {"tau", run.tau.size()},
      {"tau_cmd", run.tau_cmd.size()},
      {"tau_ext", run.tau_ext.size()},
      {"r", run.r.size()},
      {"CD", run.CD.size()},
      {"r_CD", run.r_CD.size()},
      {"x", run.x.size()},
      {"x_d", run.x_d.size()},
      {"e_pos", run.e_pos.size()},
      {"e_ori", run.e_ori.size()},
      {"contact_force", run.contact_force.size()},
      {"contact_point", run.contact_point.size()},
      {"penetration", run.penetration.size()},
      {"penetration_rate", run.penetration_rate.size()},
      {"contact_point_speed", run.contact_point_speed.size()},
      {"contact_force_total", run.contact_force_total.size()},
      {"contact_link", run.contact_link.size()},
      {"mode", run.mode.size()},
  };
  // Measured q, q̇ exist only when sensors are simulated: empty or one per tick.
  for (const auto& [field, size] : {std::pair<const char*, std::size_t>{"q_meas", run.q_meas.size()},
                                    std::pair<const char*, std::size_t>{"qd_meas", run.qd_meas.size()}})
    if (size != 0 && size != n)
      invalid("run '" + run.name + "': " + field + " has " + std::to_string(size) + " rows but t has " +
              std::to_string(n) + " (one row per tick, or none)");
  if (run.q_meas.size() != run.qd_meas.size())
    invalid("run '" + run.name + "': q_meas has " + std::to_string(run.q_meas.size()) + " rows but qd_meas " +
            std::to_string(run.qd_meas.size()) + " (both or neither)");
  for (const auto& [field, size] : sizes) {
    if (size != n) {
      invalid("run '" + run.name + "': " + field + " has " + std::to_string(size) + " rows but t has " +
              std::to_string(n) + " (one row per tick)");
    }
  }
}

// Metric names over all runs, each once, in first-seen order.
std::vector<std::string> metricUnion(const std::vector<RunResult>& runs) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const RunResult& run : runs) {
    for (const auto& m : run.metrics) {
      if (seen.insert(m.first).second) names.push_back(m.first);
    }
  }
  return names;
}

void validateSummaryFields(const std::vector<RunResult>& runs, const std::vector<std::string>& summary_parameters) {
  std::set<std::string> seen{"name", "status"};
  auto add = [&](const std::string& field, const char* role) {
    if (field.empty()) invalid(std::string("empty ") + role + " name for /summary");
    if (!seen.insert(field).second) {
      invalid("/summary field '" + field + "' (" + role + ") clashes with another field (name, status, " +
              "summary parameters and metrics share one table)");
    }
  };
  for (const std::string& p : summary_parameters) add(p, "summary parameter");
  for (const std::string& m : metricUnion(runs)) add(m, "metric");
}

void validate(const std::vector<RunResult>& runs, const std::vector<std::string>& summary_parameters) {
  std::set<std::string> names;
  for (const RunResult& run : runs) {
    validateRunName(run.name);
    if (!names.insert(run.name).second) invalid("run name '" + run.name + "' used twice");
    validateAttributeNames(run);
    validateTickCounts(run);
  }
  validateSummaryFields(runs, summary_parameters);
}

// ---------------------------------------------------------------------------
// Contents.

template <class Vec>
std::vector<double> flatten(const std::vector<Vec>& rows) {
  std::vector<double> out;
  out.reserve(rows.size() * static_cast<std::size_t>(Vec::SizeAtCompileTime));
  for (const Vec& row : rows) out.insert(out.end(), row.data(), row.data() + row.size());
  return out;
}

// [tick][link][xyz], row-major.
std::vector<double> flatten(const std::vector<std::array<Vec3, kNumJoints>>& rows) {
  std::vector<double> out;
  out.reserve(rows.size() * kNumJoints * 3);
  for (const auto& row : rows) {
    for (const Vec3& v : row) out.insert(out.end(), v.data(), v.data() + 3);
  }
  return out;
}

void writeTickDatasets(hid_t g, const RunResult& run) {
  const hsize_t n = run.numTicks();
  const hsize_t j = kNumJoints;
  writeDataset(g, "t", {n}, run.t, "s", "time of controller tick k");
  writeDataset(g, "q", {n, j}, flatten(run.q), "rad", "joint positions, true plant state at t_k");
  writeDataset(g, "qd", {n, j}, flatten(run.qd), "rad/s", "joint velocities, true plant state at t_k");
  if (!run.q_meas.empty()) {
    writeDataset(g, "q_meas", {n, j}, flatten(run.q_meas), "rad", "joint positions the controller measured at t_k");
    writeDataset(g, "qd_meas", {n, j}, flatten(run.qd_meas), "rad/s", "joint velocities the controller measured at t_k");
  }
  writeDataset(g, "tau", {n, j}, flatten(run.tau), "N*m",
               "joint torque computed at t_k after saturation, applied over [t_k, t_k+1)");
  writeDataset(g, "tau_cmd", {n, j}, flatten(run.tau_cmd), "N*m", "joint torque at t_k before saturation");
  writeDataset(g, "tau_ext", {n, j}, flatten(run.tau_ext), "N*m",
               "sum of J_K^T F_K of the contact model at t_k (ground truth for r)");
  writeDataset(g, "r", {n, j}, flatten(run.r), "N*m", "momentum residual (observer output)");
  writeDataset(g, "CD", {n}, run.CD, "1", "collision detection index, eq. (23)");
  writeDataset(g, "r_CD", {n}, run.r_CD, "N*m", "residual of the detection index, eq. (25)");
  writeDataset(g, "x", {n, 6}, flatten(run.x), "m,m,m,rad,rad,rad",
               "end-effector position and ZYX angles of R R0^T");
  writeDataset(g, "x_d", {n, 6}, flatten(run.x_d), "m,m,m,rad,rad,rad",
               "desired end-effector position and ZYX angles");
  writeDataset(g, "e_pos", {n, 3}, flatten(run.e_pos), "m", "position error x_d - x");
  writeDataset(g, "e_ori", {n, 3}, flatten(run.e_ori), "rad", "orientation error (ZYX angles) x_d - x");
  writeDataset(g, "contact_force", {n, j, 3}, flatten(run.contact_force), "N",
               "contact force on each link (1..7), world frame, acting on the robot");
  writeDataset(g, "contact_point", {n, j, 3}, flatten(run.contact_point), "m",
               "contact point on each link (1..7), world frame");
  writeDataset(g, "penetration", {n, j}, flatten(run.penetration), "m", "penetration depth per link, 0 without contact");
  writeDataset(g, "penetration_rate", {n, j}, flatten(run.penetration_rate), "m/s", "penetration rate per link");
  writeDataset(g, "contact_point_speed", {n, j}, flatten(run.contact_point_speed), "m/s",
               "speed of the link's material point at its contact point (0 without contact)");
  writeDataset(g, "contact_force_total", {n, 3}, flatten(run.contact_force_total), "N",
               "sum of the contact forces on the robot, world frame");
  writeDataset(g, "contact_link", {n}, run.contact_link, "1", "link with the largest contact force, 1..7, 0 = none");
  writeDataset(g, "mode", {n}, run.mode, "1", "0 tracking, 1 reacting, 2 relaxed, 3 aborted, 4 stopped");
}

void writeEvents(hid_t g, const std::vector<RunEvent>& events) {
  std::vector<double> t, value;
  std::vector<std::string> kind;
  std::vector<int> index;
  for (const RunEvent& e : events) {
    t.push_back(e.t_s);
    kind.push_back(e.kind);
    index.push_back(e.index);
    value.push_back(e.value);
  }
  Table table(events.size());
  table.addDouble("t", std::move(t));
  table.addString("kind", std::move(kind), kMinKindWidth);
  table.addInt("index", std::move(index));
  table.addDouble("value", std::move(value));
  table.write(g, "events", "run events: t [s], kind, index (link or joint 1..7, 0 none), value");
}

void writeRun(hid_t runs_group, const RunResult& run, bool time_series) {
  const Handle g = createGroup(runs_group, run.name);
  for (const auto& [name, value] : run.parameters) writeAttribute(g.id(), name, value);
  writeStringAttribute(g.id(), "status", run.status);
  for (const auto& [name, value] : run.metrics) writeDoubleAttribute(g.id(), name, {}, &value);
  for (const auto& [name, value] : run.text_metrics) writeStringAttribute(g.id(), name, value);
  if (!time_series) return;
  writeTickDatasets(g.id(), run);
  writeEvents(g.id(), run.events);
}

double summaryParameter(const RunResult& run, const std::string& name) {
  for (const auto& [key, value] : run.parameters) {
    if (key != name) continue;
    if (const auto* d = std::get_if<double>(&value)) return *d;
    break;  // present but not a double
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double metric(const RunResult& run, const std::string& name) {
  for (const auto& [key, value] : run.metrics) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void writeSummary(hid_t file, const std::vector<RunResult>& runs, const std::vector<std::string>& summary_parameters) {
  std::vector<std::string> names, statuses;
  for (const RunResult& run : runs) {
    names.push_back(run.name);
    statuses.push_back(run.status);
  }
  auto column = [&](auto value_of) {
    std::vector<double> values;
    for (const RunResult& run : runs) values.push_back(value_of(run));
    return values;
  };
  Table table(runs.size());
  table.addString("name", std::move(names), kMinNameWidth);
  for (const std::string& p : summary_parameters) {
    table.addDouble(p, column([&](const RunResult& run) { return summaryParameter(run, p); }));
  }
  table.addString("status", std::move(statuses), kMinNameWidth);
  for (const std::string& m : metricUnion(runs)) {
    table.addDouble(m, column([&](const RunResult& run) { return metric(run, m); }));
  }
  // Text metrics (e.g. links_hit) as string columns, "" where a run lacks one.
  std::vector<std::string> text_names;
  for (const RunResult& run : runs)
    for (const auto& [key, value] : run.text_metrics)
      if (std::find(text_names.begin(), text_names.end(), key) == text_names.end()) text_names.push_back(key);
  for (const std::string& m : text_names) {
    std::vector<std::string> values;
    for (const RunResult& run : runs) {
      std::string v;
      for (const auto& [key, value] : run.text_metrics)
        if (key == m) v = value;
      values.push_back(v);
    }
    table.addString(m, std::move(values), kMinNameWidth);
  }
  table.write(file, "summary", "one row per run: name, summary parameters, status, metrics (NaN where missing)");
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

void writeRootAttributes(hid_t file, const FileInfo& info, const WriteOptions& options) {
  writeStringAttribute(file, "software_version",
                       options.software_version.empty() ? LWR_SOFTWARE_VERSION : options.software_version);
  writeStringAttribute(file, "git_commit", options.git_commit.empty() ? LWR_GIT_COMMIT : options.git_commit);
  writeStringAttribute(file, "created_utc", info.created_utc.empty() ? utcNow() : info.created_utc);
  writeStringAttribute(file, "command_line", info.command_line);
  writeStringAttribute(file, "schema_version", kSchemaVersion);
  for (const auto& [name, value] : options.root_attributes) writeStringAttribute(file, name, value);
  for (const auto& [name, values] : options.root_string_lists) writeStringListAttribute(file, name, values);
}

Handle createFile(const std::string& file_path) {
  const Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate failed");
  // SEMI: closing fails (instead of silently staying open) if an object leaked.
  check(H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_SEMI), "H5Pset_fclose_degree failed");
  return Handle(H5Fcreate(file_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()), H5Fclose,
                "cannot create '" + file_path + "'");
}

Handle createTimingGroup(hid_t file, const WriteOptions& options) {
  Handle timing = createGroup(file, "timing");
  writeStringAttribute(timing.id(), "description",
                       "wall-clock and CPU times, host and worker ids; not part of any equality check");
  for (const auto& [name, value] : options.timing_attributes) writeAttribute(timing.id(), name, value);
  return timing;
}

// Creates (truncating) and fills `file_path`, then closes it. Every HDF5
// object is scoped inside, so the close below really closes the file.
void writeFile(const std::string& file_path, const std::vector<RunResult>& runs, const FileInfo& info,
               const std::vector<std::string>& summary_parameters, const WriteOptions& options) {
  Handle file = createFile(file_path);
  writeRootAttributes(file.id(), info, options);
  {
    const Handle runs_group = createGroup(file.id(), "runs");
    for (const RunResult& run : runs) writeRun(runs_group.id(), run, options.time_series);
  }
  writeSummary(file.id(), runs, summary_parameters);
  createTimingGroup(file.id(), options);
  check(file.close(), "cannot close (flush) '" + file_path + "'");
}

// The /summary rows of the sources as attribute-only runs, so that the
// assembled /summary is built by the same writeSummary (same column order
// and NaN/"" rules) as a file written in one go. Each file's /summary is read
// once.
std::vector<RunResult> summaryRowsOf(const std::vector<RunSource>& sources, std::vector<std::string>& parameters) {
  std::vector<RunResult> rows;
  std::set<std::string> seen;
  struct Indexed {
    H5Summary summary;
    std::map<std::string, std::size_t> row_of;  // run name -> row: shards hold thousands
  };
  std::map<std::string, Indexed> summaries;
  std::string first_file;
  for (const RunSource& source : sources) {
    auto it = summaries.find(source.file);
    if (it == summaries.end()) {
      Indexed loaded{readSummary(source.file), {}};
      for (std::size_t i = 0; i < loaded.summary.rows.size(); ++i) loaded.row_of.emplace(loaded.summary.rows[i].name, i);
      it = summaries.emplace(source.file, std::move(loaded)).first;
      if (first_file.empty()) {
        first_file = source.file;
        parameters = it->second.summary.parameter_names;
      } else if (it->second.summary.parameter_names != parameters) {
        throw std::invalid_argument("assembleRunFiles: '" + source.file + "' has other summary parameters than '" +
                                    first_file + "'");
      }
    }
    const H5Summary& summary = it->second.summary;
    if (!seen.insert(source.run).second)
      throw std::invalid_argument("assembleRunFiles: run name '" + source.run + "' used twice");
    const auto found = it->second.row_of.find(source.run);
    if (found == it->second.row_of.end())
      throw std::invalid_argument("assembleRunFiles: '" + source.file + "' has no /summary row '" + source.run + "'");
    const H5SummaryRow* row = &summary.rows[found->second];
    RunResult r;
    r.name = row->name;
    r.status = row->status;
    for (std::size_t i = 0; i < parameters.size(); ++i) r.parameters.emplace_back(parameters[i], row->parameters[i]);
    for (std::size_t i = 0; i < summary.metric_names.size(); ++i)
      r.metrics.emplace_back(summary.metric_names[i], row->metrics[i]);
    for (std::size_t i = 0; i < summary.text_metric_names.size(); ++i)
      r.text_metrics.emplace_back(summary.text_metric_names[i], row->text_metrics[i]);
    rows.push_back(std::move(r));
  }
  return rows;
}

herr_t collectName(const char* name, void* out) noexcept {
  try {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  } catch (...) {  // no exception may cross the C library
    return -1;
  }
}

// Attributes one by one, in creation order. H5Ocopy of a group whose
// attributes are in dense storage (more than 8) and include variable-length
// strings crashes in HDF5 1.10 (H5T__conv_vlen via H5A__dense_post_copy_file_all),
// so run groups are copied by hand; their datasets (two compact attributes
// each) go through H5Ocopy, which keeps chunks and filters as they are.
void copyAttributes(hid_t src, hid_t dst) {
  std::vector<std::string> names;
  auto op = [](hid_t, const char* name, const H5A_info_t*, void* out) noexcept { return collectName(name, out); };
  check(H5Aiterate2(src, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, op, &names), "cannot list attributes");
  for (const std::string& name : names) {
    const Handle attr(H5Aopen(src, name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open attribute '" + name + "'");
    const Handle type(H5Aget_type(attr.id()), H5Tclose, "H5Aget_type failed");
    if (H5Tget_class(type.id()) == H5T_STRING && H5Tis_variable_str(type.id()) > 0) {
      const Handle memory = stringType(H5T_VARIABLE);
      char* data = nullptr;
      check(H5Aread(attr.id(), memory.id(), &data), "cannot read attribute '" + name + "'");
      const std::string value = data ? data : "";
      H5free_memory(data);
      writeStringAttribute(dst, name, value);
      continue;
    }
    // Fixed-size values (float64 scalars and vectors): the bytes as stored.
    const Handle space(H5Aget_space(attr.id()), H5Sclose, "H5Aget_space failed");
    const hssize_t points = H5Sget_simple_extent_npoints(space.id());
    std::vector<unsigned char> buffer(static_cast<std::size_t>(std::max<hssize_t>(points, 0)) * H5Tget_size(type.id()));
    if (!buffer.empty()) check(H5Aread(attr.id(), type.id(), buffer.data()), "cannot read attribute '" + name + "'");
    const Handle copy(H5Acreate2(dst, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                      "cannot create attribute '" + name + "'");
    if (!buffer.empty()) check(H5Awrite(copy.id(), type.id(), buffer.data()), "cannot write attribute '" + name + "'");
  }
}

void copyGroup(hid_t src_file, const std::string& src_path, hid_t dst_parent, const std::string& dst_name) {
  const Handle src(H5Gopen2(src_file, src_path.c_str(), H5P_DEFAULT), H5Gclose, "cannot open '" + src_path + "'");
  const Handle dst = createGroup(dst_parent, dst_name);
  copyAttributes(src.id(), dst.id());
  std::vector<std::string> links;
  auto op = [](hid_t, const char* name, const H5L_info_t*, void* out) noexcept { return collectName(name, out); };
  check(H5Literate(src.id(), H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, op, &links), "cannot list '" + src_path + "'");
  for (const std::string& link : links) {
    check(H5Ocopy(src.id(), link.c_str(), dst.id(), link.c_str(), H5P_DEFAULT, H5P_DEFAULT),
          "cannot copy '" + src_path + "/" + link + "'");
  }
}

// Whether every component of `path` (a/b/c) exists in `file`: H5Lexists
// fails, rather than answering no, when an intermediate group is missing.
bool pathExists(hid_t file, const std::string& path) {
  std::size_t pos = 0;
  while (true) {
    const std::size_t slash = path.find('/', pos);
    const std::string prefix = path.substr(0, slash);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    pos = slash + 1;
  }
}

void assembleFile(const std::string& file_path, const std::vector<RunSource>& sources, const FileInfo& info,
                  const WriteOptions& options) {
  std::vector<std::string> parameters;
  const std::vector<RunResult> rows = summaryRowsOf(sources, parameters);
  Handle file = createFile(file_path);
  writeRootAttributes(file.id(), info, options);
  {
    const Handle runs_group = createGroup(file.id(), "runs");
    const Handle timing = createTimingGroup(file.id(), options);
    // Consecutive runs of one file share its open handle (one part per run
    // for lwr-batch, but shards hold many).
    std::string open_name;
    std::optional<Handle> part;
    for (const RunSource& source : sources) {
      if (!part || source.file != open_name) {
        part.reset();
        part.emplace(H5Fopen(source.file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                     "cannot open '" + source.file + "'");
        open_name = source.file;
      }
      copyGroup(part->id(), "runs/" + source.run, runs_group.id(), source.run);
      if (!source.timing.empty() && pathExists(part->id(), source.timing))
        copyGroup(part->id(), source.timing, timing.id(), source.run);
    }
  }
  writeSummary(file.id(), rows, parameters);
  check(file.close(), "cannot close (flush) '" + file_path + "'");
}

// Removes a temporary file left by a failed write. Only a regular file: if
// something else (say a directory) holds the name, it is not ours.
void removeTemporary(const std::string& tmp) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(tmp, ec)) std::filesystem::remove(tmp, ec);
}

// `write(tmp)` into path + ".tmp", then replaceDurably. Any failure removes
// the temporary; bad input (invalid_argument) passes through as it is, every
// other error becomes "<who>: cannot write '<path>': ..." with HDF5's first
// message.
template <class Write>
void writeDurably(const std::string& path, const char* who, Write write) {
  const std::string tmp = path + ".tmp";
  const ErrorCapture capture;
  try {
    write(tmp);
    replaceDurably(tmp, path);
  } catch (const std::invalid_argument&) {
    removeTemporary(tmp);
    throw;
  } catch (const std::exception& e) {
    removeTemporary(tmp);
    std::string message = std::string(who) + ": cannot write '" + path + "': " + e.what();
    if (!capture.firstError().empty()) message += " [HDF5: " + capture.firstError() + "]";
    throw std::runtime_error(message);
  }
}

}  // namespace

void writeRunsToHdf5(const std::string& path, const std::vector<RunResult>& runs, const FileInfo& info,
                     const std::vector<std::string>& summary_parameters) {
  writeRunsToHdf5(path, runs, info, summary_parameters, WriteOptions{});
}

void assembleRuns(const std::string& path, const std::vector<RunSource>& runs, const FileInfo& info,
                  const WriteOptions& options) {
  writeDurably(path, "assembleRuns", [&](const std::string& tmp) { assembleFile(tmp, runs, info, options); });
}

// Each part's runs in its /summary order; the part's /timing goes with its
// first run.
void assembleRunFiles(const std::string& path, const std::vector<std::string>& parts, const FileInfo& info,
                      const WriteOptions& options) {
  std::vector<RunSource> sources;
  const ErrorCapture capture;
  try {
    for (const std::string& part : parts) {
      const H5Summary summary = readSummary(part);
      for (std::size_t i = 0; i < summary.rows.size(); ++i)
        sources.push_back(RunSource{part, summary.rows[i].name, i == 0 ? "timing" : ""});
    }
  } catch (const std::exception& e) {
    std::string message = "assembleRunFiles: cannot read the parts of '" + path + "': " + e.what();
    if (!capture.firstError().empty()) message += " [HDF5: " + capture.firstError() + "]";
    throw std::runtime_error(message);
  }
  assembleRuns(path, sources, info, options);
}

void writeRunsToHdf5(const std::string& path, const std::vector<RunResult>& runs, const FileInfo& info,
                     const std::vector<std::string>& summary_parameters, const WriteOptions& options) {
  validate(runs, summary_parameters);
  writeDurably(path, "writeRunsToHdf5",
               [&](const std::string& tmp) { writeFile(tmp, runs, info, summary_parameters, options); });
}

}  // namespace lwr
