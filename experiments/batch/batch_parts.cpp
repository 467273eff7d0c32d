#include "experiments/batch/batch_parts.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <system_error>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "experiments/io/atomic_file.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"
#include "lwr_version.h"

namespace lwr::batch {
namespace fs = std::filesystem;
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string hostName() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string manifestText(const Grid& grid, bool series, const std::optional<Shard>& shard) {
  return "lwr-batch parts manifest 2\nsoftware_version: " + std::string(LWR_SOFTWARE_VERSION) +
         "\nsave: " + (series ? "series" : "summary") + "\ncases: " + std::to_string(caseCount(grid)) +
         (shard ? "\nshard: " + shard->text() : std::string()) + "\ngrid:\n" + grid.text;
}

BatchFolder::BatchFolder(std::string dir, const std::string& manifest, bool resume) : dir_(std::move(dir)) {
  for (int attempt = 0;; ++attempt) {
    if (lock(resume)) break;
    if (attempt == 10) throw std::runtime_error("'" + dir_ + "' keeps vanishing while it is being locked");
  }
  const std::string manifest_path = (fs::path(dir_) / "manifest.txt").string();
  std::error_code ec;
  if (!fs::exists(manifest_path, ec)) {
    writeTextDurably(manifest_path, manifest);
  } else {
    const std::string found = readText(manifest_path);
    if (found.rfind("lwr-batch parts manifest 1\n", 0) == 0)
      throw OptionError("--resume: '" + dir_ + "' was written by an older lwr-batch (one part file per case); "
                        "finish it with that version, or remove it");
    if (found != manifest)
      throw OptionError("--resume: '" + dir_ +
                        "' belongs to a different batch (grid text, software version, --save or --shard differ "
                        "from its manifest.txt); remove it or choose another --output");
  }
  // Who holds the lock, for the message of a second lwr-batch on this folder.
  std::ofstream((fs::path(dir_) / "lock").string(), std::ios::trunc) << ::getpid() << "\n";
}

bool BatchFolder::lock(bool resume) {
  const bool created = ::mkdir(dir_.c_str(), 0755) == 0;
  if (!created && errno != EEXIST) throw std::system_error(errno, std::generic_category(), "cannot create '" + dir_ + "'");
  fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) {
    if (errno == ENOENT) return false;
    throw std::system_error(errno, std::generic_category(), "cannot open '" + dir_ + "'");
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw std::system_error(err, std::generic_category(), "cannot lock '" + dir_ + "'");
    std::string pid = readText((fs::path(dir_) / "lock").string());
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    throw OptionError("'" + dir_ + "' is in use by another lwr-batch (pid " + (pid.empty() ? "unknown" : pid) +
                      ") running or resuming the same batch; wait for it or stop it, then --resume");
  }
  // The holder we waited for may have finished and removed the folder: is our fd still the path's?
  struct stat by_fd {}, by_path {};
  if (::fstat(fd_, &by_fd) != 0 || ::stat(dir_.c_str(), &by_path) != 0 || by_fd.st_ino != by_path.st_ino ||
      by_fd.st_dev != by_path.st_dev) {
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  if (!created && !resume) {
    ::close(fd_);
    fd_ = -1;
    throw OptionError("'" + dir_ + "' exists (an interrupted batch?): use --resume to finish it, or remove it");
  }
  return true;
}

BatchFolder::~BatchFolder() {
  if (fd_ >= 0) ::close(fd_);
}

void BatchFolder::remove() { fs::remove_all(dir_); }

void killPoint(const std::string& where) {
  static const char* const wanted = std::getenv("LWR_BATCH_KILL_AT");
  if (wanted && where == wanted) std::raise(SIGKILL);
}

RunResult runCase(const GridCase& c, bool series, const StrategyFactory& strategy) {
  RunResult run;
  try {
    run = runScenario(c.scenario, strategy);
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
    slim.model_files = std::move(run.model_files);  // small, and the file must name them (docs/schema.md)
    run = std::move(slim);
  }
  return run;
}

void Progress::update(std::size_t failed, bool force) {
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

void Progress::finish(std::size_t failed) {
  if (!enabled_) return;
  update(failed, true);
  std::fprintf(stderr, "\n");
}

}  // namespace lwr::batch
