// The batch loop (batch_runner.h): workers run cases, this thread writes
// each finished case to its part and assembles the output file.
#include "experiments/batch/batch_runner.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "analysis/metrics.h"
#include "experiments/batch/batch_parts.h"
#include "experiments/io/run_file_writer.h"
#include "experiments/io/run_journal.h"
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
// result for the writer (the calling thread). A worker takes case k of `todo`
// only while k < written + window (written: the cases of `todo` the writer
// has appended), which bounds the finished cases held for writing in case
// order. Stopped and joined on destruction, whatever happens in the writer.
class Workers {
 public:
  Workers(const Grid& grid, const std::vector<std::size_t>& todo, bool series, const StrategyFactory& strategy,
          unsigned threads, std::size_t window)
      : grid_(grid), todo_(todo), series_(series), strategy_(strategy), window_(window) {
    for (unsigned w = 0; w < threads && !todo_.empty(); ++w) threads_.emplace_back([this, w] { work(w); });
  }
  ~Workers() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    may_take_.notify_all();
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  // The next finished case, or nothing when `until` passes first.
  std::optional<Finished> next(std::optional<Clock::time_point> until) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto has = [&] { return !queue_.empty(); };
    if (until) {
      if (!ready_.wait_until(lock, *until, has)) return std::nullopt;
    } else {
      ready_.wait(lock, has);
    }
    Finished f = std::move(queue_.front());
    queue_.pop_front();
    return f;
  }

  void written(std::size_t count) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      written_ = count;
    }
    may_take_.notify_all();
  }

 private:
  // Case i, built here (grid.h: on demand); the pre-pass has validated it, so
  // a failure to build is the machine's (a failed case, as in batch::runCase).
  RunResult runCase(std::size_t i) const {
    try {
      return batch::runCase(grid_.at(i), series_, strategy_);
    } catch (const std::exception& e) {
      RunResult run;
      run.name = caseName(i, grid_.size());
      run.status = RunStatus::failure(e.what());
      return run;
    }
  }

  void work(unsigned worker) {
    while (true) {
      std::size_t k = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        may_take_.wait(lock, [&] { return stop_ || next_ < written_ + window_; });
        if (stop_ || next_ >= todo_.size()) return;
        k = next_++;
      }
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
  const StrategyFactory& strategy_;
  const std::size_t window_;
  std::mutex mutex_;
  std::condition_variable ready_, may_take_;
  std::deque<Finished> queue_;
  std::size_t next_ = 0, written_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

// One call of runBatch: its folder, journal, output file and report.
class BatchRun {
 public:
  BatchRun(const Grid& grid, const BatchOptions& options)
      : grid_(grid), options_(options), series_(savesSeries(grid, options.save)),
        dir_(partsDirectory(options.output)), host_(batch::hostName()), selected_(selectedCases(grid, options.shard)) {
    report_.cases = batch::caseCount(grid);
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
    batch::BatchFolder folder(dir_, batch::manifestText(grid_, series_, options_.shard), options_.resume);
    journal_ = scanJournal(dir_);
    for (const std::string& f : journal_.damaged)
      std::fprintf(stderr, "lwr-batch: the journal file '%s' is damaged; its unreadable cases run again\n", f.c_str());
    const std::vector<std::size_t> todo = casesToRun();
    const unsigned threads =
        static_cast<unsigned>(std::min<std::size_t>(report_.jobs, std::max<std::size_t>(1, todo.size())));
    RunFileWriter out(options_.output, FileInfo{options_.command_line, ""}, fileOptions(), summaryParameters(grid_));
    JournalWriter journal(dir_, journal_.next_sequence,
                          [](std::size_t n) { batch::killPoint("commit:" + std::to_string(n)); });
    batch::Progress progress(options_.progress, selected_.size(), report_.reused);
    {
      // Held for writing in case order: a few cases per worker with time series (megabytes each).
      const std::size_t window = series_ ? 4 * std::size_t{threads} : std::max<std::size_t>(256, 16 * threads);
      Workers workers(grid_, todo, series_, options_.strategy, threads, window);
      progress.update(0, true);
      try {
        writeCases(workers, journal, out, progress);
      } catch (...) {
        keepWhatFinished(journal);
        throw;
      }
    }
    progress.finish(report_.failed);
    timed([&] {
      commit(journal);
      // The journal's last groups are synced while the tables are written;
      // every case is durable in the journal before OUT appears.
      out.finish({{"wall_time_s", secondsSince(t0_)},
                  {"description_cases", std::string("/timing/cases: one row per case")}},
                 [&] {
                   journal.sync();
                   batch::killPoint("rename");
                 });
    });
    batch::killPoint("renamed");
    report_.wall_s = secondsSince(t0_);
    report_.after_last_s = secondsSince(last_case_);
    // Failed cases keep their journal, so that --resume can run them again.
    report_.parts_kept = options_.keep_parts || report_.failed > 0;
    if (!report_.parts_kept) folder.remove();
    return report_;
  }

 private:
  // The selected cases without an ok journal record (all of them in a new folder).
  std::vector<std::size_t> casesToRun() {
    std::vector<std::size_t> todo;
    for (const std::size_t i : selected_) {
      const auto it = journal_.records.find(i);
      if (it != journal_.records.end() && it->second.ok) ++report_.reused;
      else todo.push_back(i);
    }
    return todo;
  }

  bool reused(std::size_t i) const {
    const auto it = journal_.records.find(i);
    return it != journal_.records.end() && it->second.ok;
  }

  // The root attributes of docs/batch.md; /timing's host and jobs (its
  // wall_time_s and description_cases follow at the end, in this order).
  WriteOptions fileOptions() const {
    WriteOptions o;
    o.time_series = series_;
    o.root_attributes = {{"grid_file", grid_.text},
                         {"batch_cases", std::to_string(batch::caseCount(grid_))},
                         {"batch_assembled", std::to_string(selected_.size())}};
    if (options_.shard) {  // what lwr-batch merge checks (batch_merge.h)
      o.root_attributes.emplace_back(kShardAttribute, options_.shard->text());
      o.root_attributes.emplace_back(kShardCasesAttribute, std::to_string(selected_.size()));
      o.root_attributes.emplace_back(kSaveAttribute, series_ ? "series" : "summary");
    }
    o.root_string_lists = gridRootLists(grid_);
    o.timing_attributes = {{"host", host_}, {"jobs", static_cast<double>(report_.jobs)}};
    return o;
  }

  // Output time, wall and this thread's CPU (the machine may be shared: CPU
  // time is what the writer itself costs).
  template <class F>
  void timed(F&& f) {
    const auto start = Clock::now();
    const double cpu_start = batch::threadCpuSeconds();
    f();
    report_.io_s += secondsSince(start);
    report_.io_cpu_s += batch::threadCpuSeconds() - cpu_start;
  }

  void commit(JournalWriter& journal) {
    journal.commit();
    report_.commits = journal.commits();
  }

  // A failure of the output file (a full disk) need not lose the finished
  // cases the journal still holds: commit them if the disk lets us.
  void keepWhatFinished(JournalWriter& journal) {
    try {
      journal.commit();
      journal.sync();
    } catch (const std::exception&) {  // the disk is full for the journal too: those cases run again
    }
  }

  // Every selected case into `out` in case order: from the journal (resume)
  // or from the workers, each finished case into the journal first.
  void writeCases(Workers& workers, JournalWriter& journal, RunFileWriter& out, batch::Progress& progress) {
    std::map<std::size_t, Finished> held;  // finished, waiting for their turn
    std::size_t written_todo = 0;
    Clock::time_point oldest_pending{};
    const auto max_age = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.commit_seconds));
    for (const std::size_t i : selected_) {
      if (reused(i)) {
        timed([&] {
          const JournalEntry e = readJournalEntry(journal_, i);
          out.append(e.run, e.timing);
        });
        continue;
      }
      while (!held.count(i)) {
        const bool pending = journal.pending() > 0;
        std::optional<Finished> f = workers.next(pending ? std::optional(oldest_pending + max_age) : std::nullopt);
        if (f) {
          last_case_ = Clock::now();
          count(*f);
          if (!pending) oldest_pending = last_case_;
          timed([&] { journal.add(f->case_index, f->run, timing(*f)); });
          progress.caseDone();
          progress.update(report_.failed);
          held.emplace(f->case_index, std::move(*f));
        }
        if (journal.pending() >= options_.commit_every ||
            (journal.pending() > 0 && Clock::now() >= oldest_pending + max_age))
          timed([&] { commit(journal); });
      }
      timed([&] { out.append(held.at(i).run, timing(held.at(i))); });
      held.erase(i);
      workers.written(++written_todo);
    }
  }

  AttributeList timing(const Finished& f) const {
    return {{"wall_time_s", f.wall_s},
            {"cpu_time_s", f.cpu_s},
            {"worker", static_cast<double>(f.worker)},
            {"host", host_},
            {"jobs", static_cast<double>(report_.jobs)}};
  }

  void count(const Finished& f) {
    ++report_.ran;
    if (!f.run.status.ok()) ++report_.failed;
    const double warnings = metricValue(f.run.metrics, "num_warnings");
    if (warnings > 0.0) {
      ++report_.warned;
      report_.warnings += static_cast<std::size_t>(warnings);
    }
  }

  const Clock::time_point t0_ = Clock::now();
  Clock::time_point last_case_ = Clock::now();
  const Grid& grid_;
  const BatchOptions& options_;
  const bool series_;
  const std::string dir_, host_;
  const std::vector<std::size_t> selected_;
  JournalIndex journal_;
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
  for (std::size_t i = 0; i < batch::caseCount(grid); ++i)
    if (!shard || shard->holds(i)) cases.push_back(i);
  return cases;
}

bool savesSeries(const Grid& grid, SaveMode mode) {
  if (mode == SaveMode::Auto) return batch::caseCount(grid) <= kSeriesCaseLimit;
  return mode == SaveMode::Series;
}

std::string partsDirectory(const std::string& output) { return output + ".parts"; }

BatchReport runBatch(const Grid& grid, const BatchOptions& options) { return BatchRun(grid, options).run(); }

}  // namespace lwr
