#pragma once
// One result file that grows a run at a time (lwr-batch, docs/design.md
// sec. 4), in the batch layout of docs/schema.md: the runs' parameters in
// the table /parameters and their metrics in /summary (a row per run each),
// their per-case timing in the table /timing/cases, and /runs/<name> only
// for a run that keeps its time series (datasets, no attributes). A run's
// cost does not depend on how many runs the file already holds (nothing
// written is read back or copied), and a summary-only run costs no HDF5
// call at all until finish() (docs/performance.md, "Batches").
//
// The data go to PATH.tmp: the root attributes at once, each run's series
// group and its new /model_files entries when appended, the three tables
// (kept as columns in memory) at finish(), which closes, syncs and renames
// PATH.tmp onto PATH. PATH.tmp is never durable: a batch
// makes its results durable in its journal (run_journal.h) and rebuilds the
// file from it after a crash. An unfinished writer (an exception, a full disk)
// closes every HDF5 object and removes PATH.tmp on destruction; PATH is then
// as it was.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "analysis/run_result.h"
#include "experiments/io/attribute_rows.h"
#include "experiments/io/hdf5_writer.h"

namespace lwr {

class RunFileWriter {
 public:
  // Creates PATH.tmp with the root attributes of `options` (as writeRunsToHdf5)
  // and /timing with options.timing_attributes. `summary_parameters`: the
  // /summary parameter columns (writeRunsToHdf5).
  RunFileWriter(const std::string& path, const FileInfo& info, const WriteOptions& options,
                std::vector<std::string> summary_parameters);
  ~RunFileWriter();
  RunFileWriter(const RunFileWriter&) = delete;
  RunFileWriter& operator=(const RunFileWriter&) = delete;

  // The run's rows of /parameters (run.parameters), /summary and
  // /timing/cases (`timing`), the run's model files not yet stored, and with
  // options.time_series its /runs/<run.name> group: the run's per-tick
  // datasets and events, or, when `series_from` names a file (lwr-batch
  // merge), a copy of that file's /runs/<run.name> datasets as stored. Bad
  // input as writeRunsToHdf5 (std::invalid_argument: a duplicate name, a
  // /summary field clash, a parameter whose type changes between runs, ...);
  // HDF5 failures throw std::runtime_error naming PATH.tmp and HDF5's reason.
  void append(const RunResult& run, const AttributeList& timing, const std::string& series_from = "");

  // Reserves `bytes` of disk space for PATH.tmp (reserveSpace,
  // experiments/io/atomic_file.h): before appends that copy series, because
  // H5Ocopy crashes (HDF5 1.10) when a write inside it fails. Failures throw
  // as append's.
  void reserve(std::uint64_t bytes);

  // Appends `timing_attributes` to /timing, writes /summary, /parameters and
  // /timing/cases, closes and syncs
  // PATH.tmp, calls `before_rename` (the batch waits there for its journal;
  // a test's kill point) and renames it onto PATH (then syncs the directory).
  // If `before_rename` throws, PATH.tmp is removed and the exception passes on.
  void finish(const AttributeList& timing_attributes, const std::function<void()>& before_rename = {});

  std::size_t runs() const;
  const std::string& path() const { return path_; }

 private:
  struct Objects;  // the open HDF5 objects
  void copySeries(const std::string& file, const std::string& run);
  void abandon();  // closes everything (also on a full disk) and removes PATH.tmp
  [[noreturn]] void fail(const std::exception& e, const std::string& first_hdf5_error) const;

  std::string path_, tmp_;
  bool time_series_ = true;
  std::set<std::string> summary_fields_;  // name, status, the parameters: metrics must not clash
  std::set<std::string> names_;
  std::map<std::string, std::string> model_files_;  // sha256 -> content, stored
  std::unique_ptr<Objects> objects_;
};

}  // namespace lwr
