#include "experiments/batch/batch_runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "analysis/hdf5_reader.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/hdf5_writer.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"
#include "lwr_version.h"

namespace lwr {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kSeriesCaseLimit = 100;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string hostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// What makes parts interchangeable: the same grid, software, save mode and
// shard. (No shard line without a shard: parts of unsharded batches written
// before shards existed still resume.)
std::string manifestText(const Grid& grid, bool series, const std::optional<Shard>& shard) {
  return "lwr-batch parts manifest 1\nsoftware_version: " + std::string(LWR_SOFTWARE_VERSION) +
         "\nsave: " + (series ? "series" : "summary") + "\ncases: " + std::to_string(grid.cases.size()) +
         (shard ? "\nshard: " + shard->text() : std::string()) + "\ngrid:\n" + grid.text;
}

// A non-negative decimal integer of at most 9 digits (no sign, no spaces):
// shard numbers come from scripts, so anything else is a mistake to report.
std::optional<std::size_t> parseCount(const std::string& s) {
  if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return static_cast<std::size_t>(std::stoul(s));
}

// A part counts as done when it opens and its one run has status ok; a
// failed or unreadable part is run again.
bool partIsOk(const std::string& path, const std::string& name) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  try {
    const H5Summary s = readSummary(path);
    return s.rows.size() == 1 && s.rows[0].name == name && s.rows[0].status.ok();
  } catch (const std::exception&) {
    return false;
  }
}

struct Finished {
  std::size_t case_index = 0;
  RunResult run;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // the worker thread's CPU time: unlike wall time, not inflated by other processes
  unsigned worker = 0;
};

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Runs one case; any exception becomes a failed case with its reason, so the
// batch goes on.
RunResult runCase(const GridCase& c, bool series) {
  RunResult run;
  try {
    run = runScenario(c.scenario);
  } catch (const std::exception& e) {
    run = RunResult{};
    run.name = c.name;
    run.status = RunStatus::failure(e.what());
    run.parameters = scenarioAttributes(c.scenario);
  }
  run.name = c.name;
  for (const auto& [k, v] : c.extra_parameters) run.parameters.emplace_back(k, v);
  if (!series) {
    // Summary mode: drop the series now rather than queue megabytes per case.
    RunResult slim;
    slim.name = std::move(run.name);
    slim.status = std::move(run.status);
    slim.parameters = std::move(run.parameters);
    slim.metrics = std::move(run.metrics);
    slim.text_metrics = std::move(run.text_metrics);
    run = std::move(slim);
  }
  return run;
}

class Progress {
 public:
  Progress(bool enabled, std::size_t total, std::size_t reused)
      : enabled_(enabled), total_(total), done_(reused), reused_(reused), t0_(Clock::now()) {}

  void update(std::size_t failed, bool force = false) {
    if (!enabled_) return;
    const double now = secondsSince(t0_);
    if (!force && now - last_ < 0.1 && done_ < total_) return;
    last_ = now;
    const std::size_t ran = done_ - reused_;
    const double rate = now > 0 ? static_cast<double>(ran) / now : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = total_ ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    std::fprintf(stderr, "\r[%s%s] %zu/%zu done, %zu failed, %.2f cases/s, ETA %.0f s   ",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(kWidth - filled), ' ').c_str(), done_, total_, failed, rate, eta);
    std::fflush(stderr);
  }
  void caseDone() { ++done_; }
  void finish(std::size_t failed) {
    if (!enabled_) return;
    update(failed, true);
    std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  std::size_t total_, done_, reused_;
  Clock::time_point t0_;
  double last_ = -1.0;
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
  for (std::size_t i = 0; i < grid.cases.size(); ++i)
    if (!shard || shard->holds(i)) cases.push_back(i);
  return cases;
}

bool savesSeries(const Grid& grid, SaveMode mode) {
  if (mode == SaveMode::Auto) return grid.cases.size() <= kSeriesCaseLimit;
  return mode == SaveMode::Series;
}

std::string partsDirectory(const std::string& output) { return output + ".parts"; }

BatchReport runBatch(const Grid& grid, const BatchOptions& options) {
  const auto t0 = Clock::now();
  const bool series = savesSeries(grid, options.save);
  const std::string dir = partsDirectory(options.output);
  const std::string manifest_path = (fs::path(dir) / "manifest.txt").string();
  const std::string manifest = manifestText(grid, series, options.shard);
  const std::vector<std::string> summary_parameters = summaryParameters(grid);
  const std::string host = hostName();

  const fs::path out_dir = fs::absolute(options.output).parent_path();
  if (!fs::is_directory(out_dir)) throw OptionError("--output: directory '" + out_dir.string() + "' does not exist");

  // --- the parts directory: new, or the one of the same batch (resume).
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!options.resume)
      throw OptionError("'" + dir + "' exists (an interrupted batch?): use --resume to finish it, or remove it");
    if (readText(manifest_path) != manifest)
      throw OptionError("--resume: '" + dir +
                        "' belongs to a different batch (grid text, software version, --save or --shard differ "
                        "from its manifest.txt); remove it or choose another --output");
    for (const auto& entry : fs::directory_iterator(dir))  // leftovers of writes cut short
      if (entry.path().extension() == ".tmp") fs::remove(entry.path(), ec);
  } else {
    fs::create_directory(dir);
    writeTextDurably(manifest_path, manifest);
  }

  const std::size_t n = grid.cases.size();
  const std::vector<std::size_t> selected = selectedCases(grid, options.shard);
  std::vector<std::string> part_paths(n);
  std::vector<char> done(n, 0);
  std::vector<std::size_t> todo;
  BatchReport report;
  report.cases = n;
  report.selected = selected.size();
  report.parts_dir = dir;
  for (const std::size_t i : selected) {
    part_paths[i] = (fs::path(dir) / (grid.cases[i].name + ".h5")).string();
    if (options.resume && partIsOk(part_paths[i], grid.cases[i].name)) {
      done[i] = 1;
      ++report.reused;
    } else {
      todo.push_back(i);
    }
  }

  unsigned jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  report.jobs = jobs;
  const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, todo.size())));

  WriteOptions root_options;
  root_options.root_attributes = {{"grid_file", grid.text}, {"batch_cases", std::to_string(n)}};
  auto assemble = [&]() {
    std::vector<std::string> parts;
    for (const std::size_t i : selected)
      if (done[i]) parts.push_back(part_paths[i]);
    WriteOptions o = root_options;
    o.root_attributes.emplace_back("batch_assembled", std::to_string(parts.size()));
    if (options.shard) {  // what lwr-batch merge checks (batch_merge.h)
      o.root_attributes.emplace_back(kShardAttribute, options.shard->text());
      o.root_attributes.emplace_back(kShardCasesAttribute, std::to_string(selected.size()));
      o.root_attributes.emplace_back(kSaveAttribute, series ? "series" : "summary");
    }
    o.timing_attributes = {{"host", host},
                           {"jobs", static_cast<double>(jobs)},
                           {"wall_time_s", secondsSince(t0)},
                           {"description_cases", std::string("/timing/<case>: that case's part timing")}};
    const auto io_start = Clock::now();
    assembleRunFiles(options.output, parts, FileInfo{options.command_line, ""}, o);
    report.io_s += secondsSince(io_start);
  };

  // --- workers: take the next case, run it, hand it to this thread.
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<Finished> queue;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::vector<std::thread> workers;
  auto work = [&](unsigned worker) {
    while (!stop) {
      const std::size_t k = next++;
      if (k >= todo.size()) break;
      const GridCase& c = grid.cases[todo[k]];
      const auto start = Clock::now();
      const double cpu_start = threadCpuSeconds();
      Finished f{todo[k], runCase(c, series), 0.0, 0.0, worker};
      f.wall_s = secondsSince(start);
      f.cpu_s = threadCpuSeconds() - cpu_start;
      {
        std::lock_guard<std::mutex> lock(mutex);
        queue.push_back(std::move(f));
      }
      ready.notify_one();
    }
  };
  // Whatever happens in the writer, the workers are stopped and joined.
  struct Joiner {
    std::vector<std::thread>& threads;
    std::atomic<bool>& stop;
    ~Joiner() {
      stop = true;
      for (std::thread& t : threads)
        if (t.joinable()) t.join();
    }
  } joiner{workers, stop};
  for (unsigned w = 0; w < threads && !todo.empty(); ++w) workers.emplace_back(work, w);

  Progress progress(options.progress, selected.size(), report.reused);
  progress.update(0, true);
  std::size_t since_checkpoint = 0;
  for (std::size_t received = 0; received < todo.size(); ++received) {
    Finished f;
    {
      std::unique_lock<std::mutex> lock(mutex);
      ready.wait(lock, [&] { return !queue.empty(); });
      f = std::move(queue.front());
      queue.pop_front();
    }
    WriteOptions part_options;
    part_options.time_series = series;
    part_options.timing_attributes = {{"wall_time_s", f.wall_s},
                                      {"cpu_time_s", f.cpu_s},
                                      {"worker", static_cast<double>(f.worker)},
                                      {"host", host},
                                      {"jobs", static_cast<double>(jobs)}};
    if (!f.run.status.ok()) ++report.failed;
    const auto io_start = Clock::now();
    writeRunsToHdf5(part_paths[f.case_index], {f.run}, FileInfo{options.command_line, ""}, summary_parameters,
                    part_options);
    report.io_s += secondsSince(io_start);
    done[f.case_index] = 1;
    ++report.ran;
    progress.caseDone();
    progress.update(report.failed);
    if (options.checkpoint_every > 0 && ++since_checkpoint >= options.checkpoint_every &&
        received + 1 < todo.size()) {
      assemble();
      since_checkpoint = 0;
    }
  }
  progress.finish(report.failed);
  assemble();
  report.wall_s = secondsSince(t0);
  // Failed cases keep their parts, so that --resume can run them again.
  report.parts_kept = options.keep_parts || report.failed > 0;
  if (!report.parts_kept) fs::remove_all(dir);
  return report;
}

}  // namespace lwr
