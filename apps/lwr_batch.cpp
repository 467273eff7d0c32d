// lwr-batch: a grid of scenarios (--grid FILE or a built-in --study) run on
// all cores into one HDF5 file, with part files so that nothing is lost and
// --resume finishes an interrupted batch. Grid syntax: docs/batch.md and
// experiments/grid.h; the file layout and exit codes: design.md sec. 7-8.
#include <boost/program_options.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

#include "experiments/batch_runner.h"
#include "experiments/grid.h"
#include "experiments/options.h"
#include "lwr_version.h"

namespace po = boost::program_options;

namespace {

constexpr int kOk = 0, kRunFailed = 1, kBadInput = 2;

std::string commandLine(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

void printDryRun(const lwr::Grid& grid, lwr::SaveMode save) {
  std::printf("%zu cases (%s), save: %s\n", grid.cases.size(), grid.source.c_str(),
              lwr::savesSeries(grid, save) ? "series" : "summary");
  const std::size_t shown = std::min<std::size_t>(grid.cases.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) {
    const lwr::GridCase& c = grid.cases[i];
    std::printf("%s", c.name.c_str());
    for (const auto& [k, v] : c.varied) std::printf("  %s=%s", k.c_str(), v.c_str());
    std::printf("\n");
  }
  if (shown < grid.cases.size()) std::printf("... (%zu more)\n", grid.cases.size() - shown);
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description desc("lwr-batch options");
  desc.add_options()("help,h", "print this help")(
      "grid", po::value<std::string>()->value_name("FILE"),
      "INI grid file: options with lists, start:step:stop ranges, linspace(a, b, n), [sample] uniform() draws")(
      "study", po::value<std::string>()->value_name("NAME"),
      "a built-in grid instead of --grid: thresholds (r_relax x r_abort) or rotor (rotor inertia x the paper's tests)")(
      "output,o", po::value<std::string>()->value_name("FILE.h5"),
      "HDF5 file to write (default results.h5); parts go to FILE.h5.parts/")(
      "jobs,j", po::value<int>()->value_name("N"), "worker threads (default: the number of cores)")(
      "save", po::value<std::string>()->value_name("MODE"),
      "summary (run attributes and /summary only) or series (also the time series); "
      "default: series up to 100 cases, summary above")(
      "checkpoint-every", po::value<int>()->value_name("N"),
      "assemble FILE.h5 from the parts every N finished cases (default 50; 0: only at the end)")(
      "resume", "run only the cases without an ok part in FILE.h5.parts/ (same grid required)")(
      "keep-parts", "keep FILE.h5.parts/ after a complete, successful batch")(
      "quiet,q", "no progress bar (it is also off when stderr is not a terminal)")(
      "dry-run", "print the number of cases and the first ones, run nothing");
  try {
    const po::variables_map vm = lwr::parseCommandLine(argc, argv, desc);
    if (vm.count("help")) {
      std::cout << "lwr-batch " << LWR_SOFTWARE_VERSION
                << ": a grid of lwr-sim scenarios on all cores, into one HDF5 file.\n"
                   "Exit codes: 0 every case ok, 1 a case failed (recorded with its reason), 2 bad input.\n"
                   "Grid syntax: docs/batch.md. Option names: lwr-sim --help.\n\n"
                << desc << "\n";
      return kOk;
    }
    if (vm.count("grid") == vm.count("study"))
      throw lwr::OptionError("give exactly one of --grid FILE and --study NAME (see --help)");
    const lwr::Grid grid = vm.count("grid")
                               ? lwr::loadGridFile(vm["grid"].as<std::string>())
                               : lwr::parseGridText(lwr::builtinStudyText(vm["study"].as<std::string>()),
                                                    "study " + vm["study"].as<std::string>());
    lwr::BatchOptions options;
    if (vm.count("output")) options.output = vm["output"].as<std::string>();
    if (vm.count("jobs")) {
      const int jobs = vm["jobs"].as<int>();
      if (jobs < 1) throw lwr::OptionError("--jobs: " + std::to_string(jobs) + " is out of range; allowed: >= 1");
      options.jobs = static_cast<unsigned>(jobs);
    }
    if (vm.count("save")) {
      const std::string save = vm["save"].as<std::string>();
      if (save == "summary") options.save = lwr::SaveMode::Summary;
      else if (save == "series") options.save = lwr::SaveMode::Series;
      else throw lwr::OptionError("--save: '" + save + "' is not allowed; allowed: summary, series");
    }
    if (vm.count("checkpoint-every")) {
      const int every = vm["checkpoint-every"].as<int>();
      if (every < 0)
        throw lwr::OptionError("--checkpoint-every: " + std::to_string(every) + " is out of range; allowed: >= 0");
      options.checkpoint_every = static_cast<std::size_t>(every);
    }
    options.resume = vm.count("resume") > 0;
    options.keep_parts = vm.count("keep-parts") > 0;
    options.progress = !vm.count("quiet") && ::isatty(STDERR_FILENO);
    options.command_line = commandLine(argc, argv);

    if (vm.count("dry-run")) {
      printDryRun(grid, options.save);
      return kOk;
    }
    const lwr::BatchReport r = lwr::runBatch(grid, options);
    std::printf("%zu cases: %zu run, %zu from parts, %zu failed; %.1f s with %u jobs (%.2f cases/s); "
                "HDF5 writing and assembly %.2f s (%.1f %% of the wall time)\nwrote %s\n",
                r.cases, r.ran, r.reused, r.failed, r.wall_s, r.jobs,
                r.wall_s > 0 ? static_cast<double>(r.ran) / r.wall_s : 0.0, r.io_s,
                r.wall_s > 0 ? 100.0 * r.io_s / r.wall_s : 0.0, options.output.c_str());
    if (r.parts_kept) std::printf("parts kept in %s%s\n", r.parts_dir.c_str(), r.failed ? " (--resume reruns the failed cases)" : "");
    return r.failed ? kRunFailed : kOk;
  } catch (const lwr::OptionError& e) {
    std::cerr << "lwr-batch: " << e.what() << "\n";
    return kBadInput;
  } catch (const po::error& e) {
    std::cerr << "lwr-batch: " << e.what() << " (see --help)\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "lwr-batch: " << e.what() << "\n";
    return kRunFailed;
  }
}
