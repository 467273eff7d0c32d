#include "experiments/io/run_file_writer.h"

#include <hdf5.h>

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "analysis/hdf5_handle.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/hdf5_file_parts.h"
#include "experiments/io/hdf5_objects.h"

namespace lwr {

using h5::check;
using h5::ErrorCapture;
using h5::Handle;

// Declared in this order so that the groups close before the file.
struct RunFileWriter::Objects {
  Objects(Handle f, std::vector<std::string> parameters)
      : file(std::move(f)), runs(h5::createGroup(file.id(), "runs")),
        timing(h5::createGroup(file.id(), "timing")), model_files(h5::createGroup(file.id(), h5::kModelFilesGroup)),
        summary(std::move(parameters)) {}
  Handle file;
  Handle runs, timing, model_files;
  h5::SummaryRows summary;
  h5::AttributeRows parameters, timing_rows;
  std::string source_name;        // the file series are copied from (merge)
  std::optional<Handle> source;   // open while consecutive runs come from it
};

RunFileWriter::RunFileWriter(const std::string& path, const FileInfo& info, const WriteOptions& options,
                             std::vector<std::string> summary_parameters)
    : path_(path), tmp_(path + ".tmp"), time_series_(options.time_series) {
  summary_fields_ = {"name", "status"};
  for (const std::string& p : summary_parameters)
    if (p.empty() || !summary_fields_.insert(p).second)
      throw std::invalid_argument("RunFileWriter: /summary parameter '" + p + "' is empty or given twice");
  const ErrorCapture capture;
  try {
    Handle file = h5::createFile(tmp_);
    h5::writeRootAttributes(file.id(), info, options);
    objects_ = std::make_unique<Objects>(std::move(file), std::move(summary_parameters));
    // /timing as createTimingGroup writes it: the description, then the attributes.
    h5::writeStringAttribute(objects_->timing.id(), "description", h5::kTimingDescription);
    for (const auto& [name, value] : options.timing_attributes) h5::writeAttribute(objects_->timing.id(), name, value);
  } catch (const std::exception& e) {
    objects_.reset();
    h5::removeTemporary(tmp_);
    fail(e, capture.firstError());
  }
}

RunFileWriter::~RunFileWriter() {
  if (!objects_) return;
  const ErrorCapture quiet;  // a failure is being reported already: no HDF5 error stack on stderr
  abandon();
}

// Closing flushes HDF5's metadata and chunk caches, which fails on a full disk
// and then leaves the file open inside the library, whose clean-up at exit
// crashes on it (HDF5 1.10). The file is to be removed anyway: its descriptor
// is moved onto an in-memory copy first (moveOpenFileToMemory, the mechanism
// of every other writer: experiments/io/atomic_file.h), so that the close
// really closes it and the disk space is freed with the name.
void RunFileWriter::abandon() {
  moveOpenFileToMemory(tmp_);
  objects_.reset();  // closes every object, the file last
  restoreFileSizeLimit();
  h5::removeTemporary(tmp_);
}

std::size_t RunFileWriter::runs() const { return names_.size(); }

void RunFileWriter::fail(const std::exception& e, const std::string& first_hdf5_error) const {
  std::string message = "cannot write '" + tmp_ + "' (becomes '" + path_ + "'): " + e.what();
  if (!first_hdf5_error.empty()) message += " [HDF5: " + first_hdf5_error + "]";
  throw std::runtime_error(message);
}

// The datasets of `file`'s /runs/<run> as stored (chunks, filters and their
// attributes: H5Ocopy), into a new group made like every other. The group is
// not copied whole: its creation-order properties are the writer's.
void RunFileWriter::copySeries(const std::string& file, const std::string& run) {
  if (!objects_->source || objects_->source_name != file) {
    objects_->source.reset();
    objects_->source.emplace(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "cannot open '" + file + "'");
    objects_->source_name = file;
  }
  const std::string from = "runs/" + run;
  const Handle src(H5Gopen2(objects_->source->id(), from.c_str(), H5P_DEFAULT), H5Gclose,
                   "'" + file + "' has no group /" + from);
  const Handle dst = h5::createGroup(objects_->runs.id(), run);
  H5G_info_t info{};
  check(H5Gget_info(src.id(), &info), "cannot list /" + from);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t size = H5Lget_name_by_idx(src.id(), ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    std::string link(static_cast<std::size_t>(check(size, "cannot list /" + from)), '\0');
    H5Lget_name_by_idx(src.id(), ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, k, link.data(), link.size() + 1, H5P_DEFAULT);
    check(H5Ocopy(src.id(), link.c_str(), dst.id(), link.c_str(), H5P_DEFAULT, H5P_DEFAULT),
          "cannot copy /" + from + "/" + link);
  }
}

void RunFileWriter::append(const RunResult& run, const AttributeList& timing, const std::string& series_from) {
  if (!objects_) throw std::logic_error("RunFileWriter::append after finish or a failure");
  h5::validateRun(run);
  if (names_.count(run.name)) throw std::invalid_argument("writeRunsToHdf5: run name '" + run.name + "' used twice");
  for (const auto& m : run.metrics)
    if (summary_fields_.count(m.first))
      throw std::invalid_argument("writeRunsToHdf5: /summary field '" + m.first +
                                  "' (metric) clashes with another field (name, status, summary parameters)");
  std::vector<const ModelFileUse*> new_files;
  for (const ModelFileUse& m : run.model_files) {
    if (!h5::isSha256Hex(m.sha256))
      throw std::invalid_argument("writeRunsToHdf5: run '" + run.name + "': model file '" + m.path +
                                  "' has the hash '" + m.sha256 + "'; allowed: 64 lowercase hex digits (SHA-256)");
    const auto it = model_files_.find(m.sha256);
    if (it != model_files_.end() && it->second != m.content)
      throw std::invalid_argument("writeRunsToHdf5: run '" + run.name +
                                  "': two model files with different texts have the hash " + m.sha256);
    if (it == model_files_.end()) new_files.push_back(&m);
  }
  // The rows first: they validate the types (invalid_argument) before the file changes.
  objects_->parameters.add(run.name, run.parameters);
  objects_->timing_rows.add(run.name, timing);
  const ErrorCapture capture;
  try {
    for (const ModelFileUse* m : new_files) {
      if (model_files_.count(m->sha256)) continue;  // the plant's and the controller's file are one
      const Handle entry = h5::createGroup(objects_->model_files.id(), m->sha256);
      h5::writeStringAttribute(entry.id(), "path", m->path);
      h5::writeStringAttribute(entry.id(), "content", m->content);
      model_files_.emplace(m->sha256, m->content);
    }
    if (time_series_ && series_from.empty()) h5::writeSeriesGroup(objects_->runs.id(), run);
    if (time_series_ && !series_from.empty()) copySeries(series_from, run.name);
  } catch (const std::exception& e) {
    fail(e, capture.firstError());
  }
  names_.insert(run.name);
  objects_->summary.add(run);
}

void RunFileWriter::reserve(std::uint64_t bytes) {
  if (!objects_) throw std::logic_error("RunFileWriter::reserve after finish or a failure");
  const ErrorCapture capture;
  try {
    h5::reserveFileSpace(objects_->file.id(), tmp_, bytes);
  } catch (const std::exception& e) {
    fail(e, capture.firstError());
  }
}

void RunFileWriter::finish(const AttributeList& timing_attributes, const std::function<void()>& before_rename) {
  if (!objects_) throw std::logic_error("RunFileWriter::finish twice or after a failure");
  const ErrorCapture capture;
  try {
    objects_->source.reset();
    for (const auto& [name, value] : timing_attributes) h5::writeAttribute(objects_->timing.id(), name, value);
    objects_->summary.write(objects_->file.id());
    objects_->parameters.write(objects_->file.id(), "parameters",
                               "one row per run, as /summary: name, every run parameter (docs/options.md), "
                               "the model files' hashes and the calibration (NaN or an empty string where a run lacks one)");
    objects_->timing_rows.write(objects_->timing.id(), "cases", "one row per case, as /summary: name, its wall and "
                                "CPU time, worker, host, jobs; not part of any equality check");
    objects_->runs.close();
    objects_->timing.close();
    objects_->model_files.close();
    // Flushed while still open, so that a full disk leaves a file that abandon() can close.
    check(H5Fflush(objects_->file.id(), H5F_SCOPE_LOCAL), "cannot flush the file");
    check(objects_->file.close(), "cannot close (flush) the file");
    objects_.reset();
    syncPath(tmp_);
  } catch (const std::exception& e) {
    const std::string first = capture.firstError();
    if (objects_) abandon();
    else h5::removeTemporary(tmp_);
    fail(e, first);
  }
  try {
    if (before_rename) before_rename();
  } catch (...) {
    h5::removeTemporary(tmp_);  // no half-finished output when the caller's last step fails
    throw;
  }
  try {
    std::filesystem::rename(tmp_, path_);
    syncPath(std::filesystem::absolute(path_).parent_path().string(), true);
  } catch (const std::exception& e) {
    h5::removeTemporary(tmp_);
    fail(e, "");
  }
}

}  // namespace lwr
