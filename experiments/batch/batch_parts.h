#pragma once
// The pieces of a batch (batch_runner.h) besides its loop: the parts
// directory and its manifest, one case run into a RunResult, the progress
// line. Internal to experiments/batch/.
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>

#include "analysis/run_result.h"
#include "experiments/batch/batch_runner.h"

namespace lwr::batch {

using Clock = std::chrono::steady_clock;

// The grid as the batch reads it, and nothing more: how many cases, and case i.
inline std::size_t caseCount(const Grid& grid) { return grid.size(); }
inline GridCase caseAt(const Grid& grid, std::size_t i) { return grid.at(i); }

double secondsSince(Clock::time_point t0);
double threadCpuSeconds();  // this thread's CPU time: unlike wall time, not inflated by other processes
std::string hostName();

// What makes a journal reusable: the same grid, software, save mode and
// shard (a line only with a shard). The first line names the folder's
// layout: 1 was one HDF5 part file per case, 2 the journal (run_journal.h).
std::string manifestText(const Grid& grid, bool series, const std::optional<Shard>& shard);

// The batch's folder OUT.parts/ (manifest.txt, the journal, `lock`), held
// with an exclusive flock(2) on the directory for the object's lifetime: the
// kernel drops the lock when the holder dies, SIGKILL included, so a stale
// lock never blocks a resume. `lock` holds the holder's pid (informative).
// Created with its manifest, or (resume) checked against it. OptionError
// (exit 2) when another process holds it (naming its pid), when it exists
// without `resume`, or belongs to another batch.
class BatchFolder {
 public:
  BatchFolder(std::string dir, const std::string& manifest, bool resume);
  ~BatchFolder();
  BatchFolder(const BatchFolder&) = delete;
  BatchFolder& operator=(const BatchFolder&) = delete;
  void remove();  // deletes the folder, still holding the lock
  const std::string& path() const { return dir_; }

 private:
  bool lock(bool resume);  // false: the folder vanished under us (its holder removed it): try again
  std::string dir_;
  int fd_ = -1;
};

// Deterministic kill points for the kill/resume tests (docs/testing.md):
// LWR_BATCH_KILL_AT=commit:N kills the process with SIGKILL inside its N-th
// journal commit (synced, not renamed), =rename inside the output's final
// rename (OUT.tmp complete and synced, not renamed), =renamed after it (before
// the folder is removed). Unset: nothing.
void killPoint(const std::string& where);

// Runs one case; any exception becomes a failed case with its reason, so the
// batch goes on. Without `series`, the time series are dropped at once.
// `strategy`: runScenario's (empty: the case's own strategy).
RunResult runCase(const GridCase& c, bool series, const StrategyFactory& strategy = {});

class Progress {
 public:
  Progress(bool enabled, std::size_t total, std::size_t reused)
      : enabled_(enabled), total_(total), done_(reused), reused_(reused), t0_(Clock::now()) {}
  void update(std::size_t failed, bool force = false);
  void caseDone() { ++done_; }
  void finish(std::size_t failed);

 private:
  bool enabled_;
  std::size_t total_, done_, reused_;
  Clock::time_point t0_;
  double last_ = -1.0;
};

}  // namespace lwr::batch
