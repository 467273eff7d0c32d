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
    h5::writeStringAttribute(objects_->timing.id(), "description",
                             "wall-clock and CPU times, host and worker ids; not part of any equality check");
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

void RunFileWriter::append(const RunResult& run, const AttributeList& timing) {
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
  const ErrorCapture capture;
  try {
    for (const ModelFileUse* m : new_files) {
      if (model_files_.count(m->sha256)) continue;  // the plant's and the controller's file are one
      const Handle entry = h5::createGroup(objects_->model_files.id(), m->sha256);
      h5::writeStringAttribute(entry.id(), "path", m->path);
      h5::writeStringAttribute(entry.id(), "content", m->content);
      model_files_.emplace(m->sha256, m->content);
    }
    h5::writeRunGroup(objects_->runs.id(), run, time_series_);
    const Handle t = h5::createGroup(objects_->timing.id(), run.name);
    h5::writeStringAttribute(t.id(), "description",
                             "wall-clock and CPU times, host and worker ids; not part of any equality check");
    for (const auto& [name, value] : timing) h5::writeAttribute(t.id(), name, value);
  } catch (const std::exception& e) {
    fail(e, capture.firstError());
  }
  names_.insert(run.name);
  objects_->summary.add(run);
}

void RunFileWriter::finish(const AttributeList& timing_attributes, const std::function<void()>& before_rename) {
  if (!objects_) throw std::logic_error("RunFileWriter::finish twice or after a failure");
  const ErrorCapture capture;
  try {
    for (const auto& [name, value] : timing_attributes) h5::writeAttribute(objects_->timing.id(), name, value);
    objects_->summary.write(objects_->file.id());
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
  if (before_rename) before_rename();
  try {
    std::filesystem::rename(tmp_, path_);
    syncPath(std::filesystem::absolute(path_).parent_path().string(), true);
  } catch (const std::exception& e) {
    h5::removeTemporary(tmp_);
    fail(e, "");
  }
}

}  // namespace lwr
