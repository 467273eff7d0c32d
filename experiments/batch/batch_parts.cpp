#include "experiments/batch/batch_parts.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/hdf5_reader.h"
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
  return "lwr-batch parts manifest 1\nsoftware_version: " + std::string(LWR_SOFTWARE_VERSION) +
         "\nsave: " + (series ? "series" : "summary") + "\ncases: " + std::to_string(grid.size()) +
         (shard ? "\nshard: " + shard->text() : std::string()) + "\ngrid:\n" + grid.text;
}

void prepareParts(const std::string& dir, const std::string& manifest, bool resume) {
  const std::string manifest_path = (fs::path(dir) / "manifest.txt").string();
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    fs::create_directory(dir);
    writeTextDurably(manifest_path, manifest);
    return;
  }
  if (!resume)
    throw OptionError("'" + dir + "' exists (an interrupted batch?): use --resume to finish it, or remove it");
  if (readText(manifest_path) != manifest)
    throw OptionError("--resume: '" + dir +
                      "' belongs to a different batch (grid text, software version, --save or --shard differ "
                      "from its manifest.txt); remove it or choose another --output");
  for (const auto& entry : fs::directory_iterator(dir))  // leftovers of writes cut short
    if (entry.path().extension() == ".tmp") fs::remove(entry.path(), ec);
}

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
