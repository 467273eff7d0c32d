// The assembler of lwr-batch: one file from the files of its parts (one run
// each) or shards (many runs each), runs copied as they are and /summary
// rebuilt (experiments/io/hdf5_writer.h).
#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "analysis/hdf5_handle.h"
#include "analysis/hdf5_reader.h"
#include "experiments/io/hdf5_file_parts.h"
#include "experiments/io/hdf5_objects.h"
#include "experiments/io/hdf5_writer.h"

namespace lwr {
namespace {

using h5::check;
using h5::createFile;
using h5::createGroup;
using h5::createTimingGroup;
using h5::ErrorCapture;
using h5::Handle;
using h5::stringType;
using h5::writeRootAttributes;
using h5::writeStringAttribute;
using h5::writeSummary;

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

// Adds to `dst`'s /model_files every entry of `src_file`'s that it lacks
// (each text once, whichever parts share it); a source without /model_files
// (written before it existed) adds none.
void copyModelFiles(hid_t src_file, hid_t dst) {
  if (H5Lexists(src_file, h5::kModelFilesGroup, H5P_DEFAULT) <= 0) return;
  const Handle src(H5Gopen2(src_file, h5::kModelFilesGroup, H5P_DEFAULT), H5Gclose, "cannot open /model_files");
  std::vector<std::string> names;
  auto op = [](hid_t, const char* name, const H5L_info_t*, void* out) noexcept { return collectName(name, out); };
  check(H5Literate(src.id(), H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, op, &names), "cannot list /model_files");
  for (const std::string& name : names) {
    if (!h5::isSha256Hex(name)) throw std::runtime_error("/model_files/" + name + " is not named by a SHA-256");
    if (H5Lexists(dst, name.c_str(), H5P_DEFAULT) > 0) continue;
    const Handle from(H5Gopen2(src.id(), name.c_str(), H5P_DEFAULT), H5Gclose, "cannot open /model_files/" + name);
    const Handle to = createGroup(dst, name);
    copyAttributes(from.id(), to.id());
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

// The sizes of the source files, plus room for the new /summary and the root.
std::uint64_t reservedBytes(const std::vector<RunSource>& sources) {
  constexpr std::uint64_t kMargin = 1 << 20;
  std::set<std::string> files;
  std::uint64_t bytes = kMargin;
  for (const RunSource& source : sources) {
    std::error_code ec;
    if (!files.insert(source.file).second) continue;
    const std::uintmax_t size = std::filesystem::file_size(source.file, ec);
    if (!ec) bytes += size;
  }
  return bytes;
}

void assembleFile(const std::string& file_path, const std::vector<RunSource>& sources, const FileInfo& info,
                  const WriteOptions& options) {
  std::vector<std::string> parameters;
  const std::vector<RunResult> rows = summaryRowsOf(sources, parameters);
  Handle file = createFile(file_path);
  // H5Ocopy crashes (HDF5 1.10) when a write inside it fails: the copies get
  // their space before they start. The parts bound what is copied from them.
  h5::reserveFileSpace(file.id(), file_path, reservedBytes(sources));
  writeRootAttributes(file.id(), info, options);
  {
    const Handle runs_group = createGroup(file.id(), "runs");
    const Handle timing = createTimingGroup(file.id(), options);
    const Handle model_files = createGroup(file.id(), h5::kModelFilesGroup);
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
        copyModelFiles(part->id(), model_files.id());
      }
      copyGroup(part->id(), "runs/" + source.run, runs_group.id(), source.run);
      if (!source.timing.empty() && pathExists(part->id(), source.timing))
        copyGroup(part->id(), source.timing, timing.id(), source.run);
    }
  }
  writeSummary(file.id(), rows, parameters);
  check(file.close(), "cannot close (flush) '" + file_path + "'");
}

}  // namespace

void assembleRuns(const std::string& path, const std::vector<RunSource>& runs, const FileInfo& info,
                  const WriteOptions& options) {
  h5::writeDurably(path, "assembleRuns", [&](const std::string& tmp) { assembleFile(tmp, runs, info, options); });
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

}  // namespace lwr
