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

double secondsSince(Clock::time_point t0);
double threadCpuSeconds();  // this thread's CPU time: unlike wall time, not inflated by other processes
std::string hostName();

// What makes parts interchangeable: the same grid, software, save mode and
// shard. (No shard line without a shard: parts of unsharded batches written
// before shards existed still resume.)
std::string manifestText(const Grid& grid, bool series, const std::optional<Shard>& shard);

// Creates `dir` with its manifest, or (resume) checks that the existing one
// belongs to this batch and removes leftovers of writes cut short.
// OptionError when it exists without `resume` or belongs to another batch.
void prepareParts(const std::string& dir, const std::string& manifest, bool resume);

// A part counts as done when it opens and its one run has status "ok"; a
// failed or unreadable part is run again.
bool partIsOk(const std::string& path, const std::string& name);

// Runs one case; any exception becomes a failed case with its reason, so the
// batch goes on. Without `series`, the time series are dropped at once.
RunResult runCase(const GridCase& c, bool series);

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
