// The batch loop (batch_runner.h): workers run cases, this thread writes
// each finished case to its part and assembles the output file.
#include "experiments/batch/batch_runner.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include "analysis/metrics.h"
#include "experiments/batch/batch_parts.h"
#include "experiments/io/hdf5_writer.h"
#include "experiments/scenario/options.h"

namespace lwr {
namespace fs = std::filesystem;
using batch::Clock;
using batch::secondsSince;
namespace {

constexpr std::size_t kSeriesCaseLimit = 100;

// A non-negative decimal integer of at most 9 digits (no sign, no spaces):
// shard numbers come from scripts, so anything else is a mistake to report.
std::optional<std::size_t> parseCount(const std::string& s) {
  if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return static_cast<std::size_t>(std::stoul(s));
}

struct Finished {
  std::size_t case_index = 0;
  RunResult run;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // the worker thread's CPU time
  unsigned worker = 0;
};

// Worker threads that take the next case of `todo`, run it and queue the
// result for the writer (the calling thread). Stopped and joined on
// destruction, whatever happens in the writer.
class Workers {
 public:
  Workers(const Grid& grid, const std::vector<std::size_t>& todo, bool series, unsigned threads)
      : grid_(grid), todo_(todo), series_(series) {
    for (unsigned w = 0; w < threads && !todo_.empty(); ++w) threads_.emplace_back([this, w] { work(w); });
  }
  ~Workers() {
    stop_ = true;
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  // The next finished case (blocks until one is).
  Finished next() {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return !queue_.empty(); });
    Finished f = std::move(queue_.front());
    queue_.pop_front();
    return f;
  }

 private:
  // Case i, built here (grid.h: on demand); the pre-pass has validated it, so
  // a failure to build is the machine's (a failed case, as in batch::runCase).
  RunResult runCase(std::size_t i) const {
    try {
      return batch::runCase(grid_.at(i), series_);
    } catch (const std::exception& e) {
      RunResult run;
      run.name = caseName(i, grid_.size());
      run.status = RunStatus::failure(e.what());
      return run;
    }
  }

  void work(unsigned worker) {
    while (!stop_) {
      const std::size_t k = next_++;
      if (k >= todo_.size()) break;
      const auto start = Clock::now();
      const double cpu_start = batch::threadCpuSeconds();
      Finished f{todo_[k], runCase(todo_[k]), 0.0, 0.0, worker};
      f.wall_s = secondsSince(start);
      f.cpu_s = batch::threadCpuSeconds() - cpu_start;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        queue_.push_back(std::move(f));
      }
      ready_.notify_one();
    }
  }

  const Grid& grid_;
  const std::vector<std::size_t>& todo_;
  const bool series_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Finished> queue_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

// One call of runBatch: its parts, what is done, the report.
class BatchRun {
 public:
  BatchRun(const Grid& grid, const BatchOptions& options)
      : grid_(grid), options_(options), series_(savesSeries(grid, options.save)),
        dir_(partsDirectory(options.output)), host_(batch::hostName()),
        selected_(selectedCases(grid, options.shard)), part_paths_(grid.size()), done_(grid.size(), 0) {
    report_.cases = grid.size();
    report_.selected = selected_.size();
    report_.parts_dir = dir_;
    report_.jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  }

  BatchReport run() {
    const fs::path out_dir = fs::absolute(options_.output).parent_path();
    if (!fs::is_directory(out_dir))
      throw OptionError("--output: directory '" + out_dir.string() + "' does not exist");
    // Every case of this call is validated before anything runs (grid.h).
    if (options_.shard) grid_.checkCases(options_.shard->index, options_.shard->count);
    else grid_.checkCases();
    batch::prepareParts(dir_, batch::manifestText(grid_, series_, options_.shard), options_.resume);
    const std::vector<std::size_t> todo = casesToRun();
    const unsigned threads =
        static_cast<unsigned>(std::min<std::size_t>(report_.jobs, std::max<std::size_t>(1, todo.size())));
    batch::Progress progress(options_.progress, selected_.size(), report_.reused);
    {
      Workers workers(grid_, todo, series_, threads);
      progress.update(0, true);
      std::size_t since_checkpoint = 0;
      for (std::size_t received = 0; received < todo.size(); ++received) {
        writePart(workers.next());
        progress.caseDone();
        progress.update(report_.failed);
        if (options_.checkpoint_every > 0 && ++since_checkpoint >= options_.checkpoint_every &&
            received + 1 < todo.size()) {
          assemble();
          since_checkpoint = 0;
        }
      }
    }
    progress.finish(report_.failed);
    assemble();
    report_.wall_s = secondsSince(t0_);
    // Failed cases keep their parts, so that --resume can run them again.
    report_.parts_kept = options_.keep_parts || report_.failed > 0;
    if (!report_.parts_kept) fs::remove_all(dir_);
    return report_;
  }

 private:
  // The selected cases without an ok part (resume) or all of them.
  std::vector<std::size_t> casesToRun() {
    std::vector<std::size_t> todo;
    for (const std::size_t i : selected_) {
      const std::string name = caseName(i, grid_.size());
      part_paths_[i] = (fs::path(dir_) / (name + ".h5")).string();
      if (options_.resume && batch::partIsOk(part_paths_[i], name)) {
        done_[i] = 1;
        ++report_.reused;
      } else {
        todo.push_back(i);
      }
    }
    return todo;
  }

  void writePart(const Finished& f) {
    WriteOptions part_options;
    part_options.time_series = series_;
    part_options.timing_attributes = {{"wall_time_s", f.wall_s},
                                      {"cpu_time_s", f.cpu_s},
                                      {"worker", static_cast<double>(f.worker)},
                                      {"host", host_},
                                      {"jobs", static_cast<double>(report_.jobs)}};
    if (!f.run.status.ok()) ++report_.failed;
    const double warnings = metricValue(f.run.metrics, "num_warnings");
    if (warnings > 0.0) {
      ++report_.warned;
      report_.warnings += static_cast<std::size_t>(warnings);
    }
    const auto io_start = Clock::now();
    writeRunsToHdf5(part_paths_[f.case_index], {f.run}, FileInfo{options_.command_line, ""},
                    summaryParameters(grid_), part_options);
    report_.io_s += secondsSince(io_start);
    done_[f.case_index] = 1;
    ++report_.ran;
  }

  // OUT from the parts done so far (docs/batch.md lists the root attributes).
  void assemble() {
    std::vector<std::string> parts;
    for (const std::size_t i : selected_)
      if (done_[i]) parts.push_back(part_paths_[i]);
    WriteOptions o;
    o.root_attributes = {{"grid_file", grid_.text},
                         {"batch_cases", std::to_string(grid_.size())},
                         {"batch_assembled", std::to_string(parts.size())}};
    if (options_.shard) {  // what lwr-batch merge checks (batch_merge.h)
      o.root_attributes.emplace_back(kShardAttribute, options_.shard->text());
      o.root_attributes.emplace_back(kShardCasesAttribute, std::to_string(selected_.size()));
      o.root_attributes.emplace_back(kSaveAttribute, series_ ? "series" : "summary");
    }
    o.root_string_lists = gridRootLists(grid_);
    o.timing_attributes = {{"host", host_},
                           {"jobs", static_cast<double>(report_.jobs)},
                           {"wall_time_s", secondsSince(t0_)},
                           {"description_cases", std::string("/timing/<case>: that case's part timing")}};
    const auto io_start = Clock::now();
    assembleRunFiles(options_.output, parts, FileInfo{options_.command_line, ""}, o);
    report_.io_s += secondsSince(io_start);
  }

  const Clock::time_point t0_ = Clock::now();
  const Grid& grid_;
  const BatchOptions& options_;
  const bool series_;
  const std::string dir_, host_;
  const std::vector<std::size_t> selected_;
  std::vector<std::string> part_paths_;
  std::vector<char> done_;
  BatchReport report_;
};

}  // namespace

Shard parseShard(const std::string& text) {
  const std::string allowed = "allowed: K/N with integers N >= 1 and 0 <= K <= N-1 (e.g. --shard "
                              "${SLURM_ARRAY_TASK_ID}/N with sbatch --array=0-(N-1))";
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw OptionError("--shard: '" + text + "' is not of the form K/N; " + allowed);
  const std::string k_text = text.substr(0, slash), n_text = text.substr(slash + 1);
  const std::optional<std::size_t> n = parseCount(n_text);
  if (!n && !n_text.empty() && n_text[0] == '-' && parseCount(n_text.substr(1)))
    throw OptionError("--shard: N = " + n_text + " in '" + text + "' is out of range; " + allowed);
  if (!n) throw OptionError("--shard: N = '" + n_text + "' in '" + text + "' is not a number; " + allowed);
  if (*n < 1) throw OptionError("--shard: N = 0 in '" + text + "' is out of range; " + allowed);
  const std::string k_range = "allowed: 0 <= K <= " + std::to_string(*n - 1) + " for N = " + std::to_string(*n);
  const std::optional<std::size_t> k = parseCount(k_text);
  if (!k && !k_text.empty() && k_text[0] == '-' && parseCount(k_text.substr(1)))
    throw OptionError("--shard: K = " + k_text + " in '" + text + "' is out of range; " + k_range);
  if (!k) throw OptionError("--shard: K = '" + k_text + "' in '" + text + "' is not a number; " + allowed);
  if (*k >= *n)
    throw OptionError("--shard: K = " + k_text + " in '" + text + "' is out of range; " + k_range +
                      " (sbatch --array=0-" + std::to_string(*n - 1) + ")");
  return Shard{*k, *n};
}

std::vector<std::size_t> selectedCases(const Grid& grid, const std::optional<Shard>& shard) {
  std::vector<std::size_t> cases;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (!shard || shard->holds(i)) cases.push_back(i);
  return cases;
}

bool savesSeries(const Grid& grid, SaveMode mode) {
  if (mode == SaveMode::Auto) return grid.size() <= kSeriesCaseLimit;
  return mode == SaveMode::Series;
}

std::string partsDirectory(const std::string& output) { return output + ".parts"; }

BatchReport runBatch(const Grid& grid, const BatchOptions& options) { return BatchRun(grid, options).run(); }

}  // namespace lwr
