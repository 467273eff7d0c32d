#pragma once
// Runs the cases of a grid (experiments/batch/grid.h) on worker threads and writes
// ONE HDF5 file (docs/schema.md, docs/design.md sec. 8), losing nothing on a crash:
//
//  - workers run runScenario() on their own cases (each run builds its own
//    Simbody System: docs/design.md sec. 9.4); they never touch HDF5, which is not
//    built thread-safe. The calling thread is the only writer.
//  - each finished case goes at once into the journal in OUT.parts/
//    (experiments/io/run_journal.h), committed (synced, renamed) every
//    `commit_every` cases or `commit_seconds` seconds, whichever comes first;
//  - the cases are appended in case order to OUT.tmp as they finish
//    (experiments/io/run_file_writer.h: /summary row i = case i, nothing ever
//    re-read), which is closed, synced and renamed to OUT at the end. A
//    SIGKILL loses the cases since the last commit and those in flight;
//  - `resume` takes the cases whose latest journal record is ok from the
//    journal and runs the rest, into a file equal to an uninterrupted run's;
//    OUT.parts/manifest.txt (grid text, software version, save mode, shard)
//    must match, or the journal belongs to another batch and resume is refused.
//    OUT.parts/ is locked (flock) while a batch uses it.
//
// Results do not depend on scheduling: cases are independent and
// deterministic, written in case order, and everything that depends on the
// machine (times, host, workers) goes to /timing only.
//
// A shard (`shard`, lwr-batch --shard K/N) runs only the cases i with
// i mod N = K (case names and numbers stay those of the whole grid) into a
// file of the same layout, with root attributes that let lwr-batch merge
// (experiments/batch/batch_merge.h) check and interleave the shards back into the
// file one unsharded run would have written.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "experiments/batch/grid.h"
#include "experiments/sim/simulator.h"

namespace lwr {

enum class SaveMode { Auto, Summary, Series };

// Shard K of N: the cases i of the grid with i mod N == index (round robin,
// so every shard gets a similar mix of the grid's slow and fast cases).
struct Shard {
  std::size_t index = 0;  // K, 0 <= K < N (SLURM_ARRAY_TASK_ID of sbatch --array=0-(N-1))
  std::size_t count = 1;  // N >= 1
  bool holds(std::size_t case_index) const { return case_index % count == index; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// Parses "K/N" (decimal digits only). Anything else, N < 1, K < 0 or K >= N
// throws OptionError naming --shard and the allowed range.
Shard parseShard(const std::string& text);

// Root attributes of a shard file, besides grid_file, batch_cases (cases in
// the whole grid) and batch_assembled (cases in this file): all strings.
inline constexpr const char* kShardAttribute = "batch_shard";              // "K/N"
inline constexpr const char* kShardCasesAttribute = "batch_shard_cases";  // cases of this shard
inline constexpr const char* kSaveAttribute = "batch_save";               // "series" or "summary"

struct BatchOptions {
  std::string output = "results.h5";
  unsigned jobs = 0;                 // 0: std::thread::hardware_concurrency()
  SaveMode save = SaveMode::Auto;    // Auto: series up to 100 cases, summary above
  std::size_t commit_every = 100;    // commit the journal every N finished cases (>= 1) ...
  double commit_seconds = 1.0;       // ... or when its oldest uncommitted case is this old (s, >= 0)
  bool resume = false;
  bool keep_parts = false;           // keep OUT.parts after a complete, successful batch
  bool progress = false;             // progress line on stderr
  std::optional<Shard> shard;        // run and write only this shard's cases
  std::string command_line;          // root attribute command_line
  // Replaces every case's strategy in its run (runScenario's `strategy`); empty: each case's own.
  // Called from the worker threads (lwrcollision.run_batch's Python strategy: one job).
  StrategyFactory strategy;
};

struct BatchReport {
  std::size_t cases = 0;   // in the grid
  std::size_t selected = 0;  // this call's cases: the shard's, or all of them
  std::size_t reused = 0;  // taken from existing parts (resume)
  std::size_t ran = 0;     // run by this call
  std::size_t failed = 0;  // cases whose status is not ok (ran by this call)
  std::size_t warned = 0;  // cases with warnings (metric num_warnings > 0; ran by this call)
  std::size_t warnings = 0;  // their warnings in all
  unsigned jobs = 0;
  double wall_s = 0.0;
  double io_s = 0.0;       // output: the HDF5 file and the journal (the writer thread)
  double io_cpu_s = 0.0;   // the writer thread's CPU time in io_s
  double after_last_s = 0.0;  // from the last case's end to the file's rename
  std::size_t commits = 0;    // journal commits
  bool parts_kept = false;
  std::string parts_dir;
};

// Whether the run groups hold time series under `mode` for this grid (the
// whole grid's size decides Auto, so that every shard of it agrees).
bool savesSeries(const Grid& grid, SaveMode mode);

// The case indices a batch with `shard` runs (all of them without one).
std::vector<std::size_t> selectedCases(const Grid& grid, const std::optional<Shard>& shard);

std::string partsDirectory(const std::string& output);

// Runs the batch. Bad input (a parts directory from another grid, an
// existing parts directory without `resume`, one in use by another process,
// a missing output directory) throws OptionError before anything runs; I/O
// failures (a full disk) throw std::runtime_error naming the file and the
// reason after the workers have stopped, with OUT untouched and the journal's
// committed cases kept for --resume.
BatchReport runBatch(const Grid& grid, const BatchOptions& options);

}  // namespace lwr
