#pragma once
// Runs the cases of a grid (experiments/grid.h) on worker threads and writes
// ONE HDF5 file (design.md sec. 7-9), losing nothing on a crash:
//
//  - workers run runScenario() on their own cases (each run builds its own
//    Simbody System: build-notes item 4); they never touch HDF5, which is not
//    built thread-safe. The calling thread is the only writer.
//  - each finished case is written at once to OUT.parts/<case>.h5 (temporary
//    name, fsync, rename), with its wall time, worker id and host in /timing;
//  - OUT is assembled from the parts (H5Ocopy of the run groups, /summary
//    rebuilt in case order) into OUT.tmp and renamed, every
//    `checkpoint_every` finished cases and at the end. A SIGKILL at any point
//    leaves the last assembled OUT plus the parts;
//  - `resume` skips the cases whose part exists with status "ok" and runs the
//    rest; OUT.parts/manifest.txt (grid text, software version, save mode)
//    must match, or the parts belong to another batch and resume is refused.
//
// Results do not depend on scheduling: cases are independent and
// deterministic, parts are assembled in case order, and everything that
// depends on the machine (times, host, workers) goes to /timing only.
#include <cstddef>
#include <string>

#include "experiments/grid.h"

namespace lwr {

enum class SaveMode { Auto, Summary, Series };

struct BatchOptions {
  std::string output = "results.h5";
  unsigned jobs = 0;                 // 0: std::thread::hardware_concurrency()
  SaveMode save = SaveMode::Auto;    // Auto: series up to 100 cases, summary above
  std::size_t checkpoint_every = 50; // assemble OUT every N finished cases; 0: only at the end
  bool resume = false;
  bool keep_parts = false;           // keep OUT.parts after a complete, successful batch
  bool progress = false;             // progress line on stderr
  std::string command_line;          // root attribute command_line
};

struct BatchReport {
  std::size_t cases = 0;   // in the grid
  std::size_t reused = 0;  // taken from existing parts (resume)
  std::size_t ran = 0;     // run by this call
  std::size_t failed = 0;  // cases whose status is not "ok" (ran by this call)
  unsigned jobs = 0;
  double wall_s = 0.0;
  double io_s = 0.0;       // HDF5: part files and assemblies (the writer thread)
  bool parts_kept = false;
  std::string parts_dir;
};

// Whether the run groups hold time series under `mode` for this grid.
bool savesSeries(const Grid& grid, SaveMode mode);

std::string partsDirectory(const std::string& output);

// Runs the batch. Bad input (a parts directory from another grid, an
// existing parts directory without `resume`, a missing output directory)
// throws OptionError before anything runs; I/O failures throw
// std::runtime_error after the workers have stopped.
BatchReport runBatch(const Grid& grid, const BatchOptions& options);

}  // namespace lwr
