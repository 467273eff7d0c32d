// lwr-batch: a grid of scenarios (--grid FILE or a built-in --study) run on
// all cores into one HDF5 file, with part files so that nothing is lost and
// --resume finishes an interrupted batch; --shard K/N runs one shard of the
// grid (one job of a cluster array) and `lwr-batch merge OUT.h5 SHARD.h5...`
// puts the shards back together (experiments/batch/batch_merge.h). Grid syntax:
// docs/batch.md and experiments/batch/grid.h; the file layout: docs/schema.md.
#include <boost/program_options.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "apps/app_main.h"
#include "experiments/batch/batch_merge.h"
#include "experiments/batch/batch_runner.h"
#include "experiments/batch/claims_study.h"
#include "experiments/batch/pipeline_study.h"
#include "experiments/batch/grid.h"
#include "experiments/scenario/options.h"
#include "lwr_version.h"

namespace po = boost::program_options;

namespace {

using lwr::app::commandLine;
using lwr::app::kOk;
using lwr::app::kRunFailed;

// The count (computed, not enumerated) and the first cases of the selection,
// each validated and start-checked; the other cases are checked when a run
// starts (docs/batch.md, "Large grids"). Time and memory do not depend on the
// grid's size.
void printDryRun(const lwr::Grid& grid, lwr::SaveMode save, const std::optional<lwr::Shard>& shard) {
  const std::size_t first = shard ? shard->index : 0, stride = shard ? shard->count : 1;
  const std::size_t selected = grid.size() > first ? (grid.size() - first + stride - 1) / stride : 0;
  const std::size_t shown = std::min<std::size_t>(selected, 10);
  grid.checkCases(first, stride, shown);
  if (shard)
    std::printf("shard %s: %zu of %zu cases (%s), save: %s\n", shard->text().c_str(), selected, grid.size(),
                grid.source.c_str(), lwr::savesSeries(grid, save) ? "series" : "summary");
  else
    std::printf("%zu cases (%s), save: %s\n", grid.size(), grid.source.c_str(),
                lwr::savesSeries(grid, save) ? "series" : "summary");
  for (std::size_t k = 0; k < shown; ++k) {
    const lwr::GridCase c = grid.at(first + k * stride);
    std::printf("%s", c.name.c_str());
    for (const auto& [name, v] : c.varied) std::printf("  %s=%s", name.c_str(), v.c_str());
    std::printf("\n");
  }
  if (shown < selected)
    std::printf("... (%zu more; the listed cases are validated, the others when the batch starts)\n",
                selected - shown);
}

constexpr const char* kMergeUsage =
    "usage: lwr-batch merge OUT.h5 SHARD.h5...\n"
    "Merges the files of lwr-batch --shard K/N (K = 0 .. N-1, any order) into OUT.h5, the file one\n"
    "unsharded lwr-batch run would have written (outside command_line, created_utc and /timing).\n"
    "Refused (exit 2, OUT not written): files that are not complete lwr-batch shards, shards of\n"
    "different grids, software versions, --save or N, a K given twice or missing.\n"
    "Exit codes: 0 merged, 1 merged but some cases failed (status in the file) or OUT could not be\n"
    "written (e.g. a full disk: nothing left behind), 2 refused.\n";

// lwr-batch merge OUT.h5 SHARD.h5...: no options besides --help, so any
// other word starting with '-' is a mistake (a stray lwr-batch option).
int mergeMain(int argc, char** argv) {
  std::vector<std::string> files;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kMergeUsage;
      return kOk;
    }
    if (arg.size() > 1 && arg[0] == '-')
      throw lwr::OptionError("merge: unknown option '" + arg + "'; " + kMergeUsage);
    files.push_back(arg);
  }
  if (files.size() < 2)
    throw lwr::OptionError(std::string("merge: give the output file and at least one shard; ") + kMergeUsage);
  const std::vector<std::string> shards(files.begin() + 1, files.end());
  const lwr::MergeReport r = lwr::mergeShards(files[0], shards, commandLine(argc, argv));
  std::printf("merged %zu shards: %zu cases, %zu failed\nwrote %s\n", r.shards, r.cases, r.failed,
              files[0].c_str());
  return r.failed ? kRunFailed : kOk;
}

po::options_description batchOptions() {
  po::options_description desc("lwr-batch options");
  desc.add_options()("help,h", "print this help")(
      "grid", po::value<std::string>()->value_name("FILE"),
      "INI grid file: options with lists, start:step:stop ranges, linspace(a, b, n), [sample] uniform() draws")(
      "study", po::value<std::string>()->value_name("NAME"),
      "a built-in grid instead of --grid (the files of experiments/studies/): thresholds (r_relax x r_abort x "
      "K_R0), rotor (rotor inertia x the paper's tests), detection (threshold methods x spike filters under noise and model error, strategy none), "
      "detection_noise (threshold scale x torque noise), integrators (6 integrators x contact stiffness x accuracy; run with --jobs 1) or claims (the paper's three "
      "tests on 200 seeded random feasible scenes, obstacle stiffness log-uniform in 1e3..1e5 N/m; the scenes are "
      "generated first, the analysis is written to /study/claims and printed) or pipeline (the collision pipeline "
      "scored over 6 random contacts per link x 3 sensor noise levels; confusion matrix in /study/pipeline, "
      "docs/pipeline.md); docs/batch.md, docs/studies.md")(
      "quick", "with --study claims: 6 scenes instead of 200 (18 cases, about half a minute); with --study pipeline: "
      "1 contact per link instead of 6")(
      "output,o", po::value<std::string>()->value_name("FILE.h5"),
      "HDF5 file to write (default results.h5); parts go to FILE.h5.parts/")(
      "jobs,j", po::value<int>()->value_name("N"), "worker threads (default: the number of cores)")(
      "save", po::value<std::string>()->value_name("MODE"),
      "summary (/parameters and /summary only) or series (also the time series); "
      "default: series up to 100 cases, summary above")(
      "commit-every", po::value<int>()->value_name("N"),
      "commit the finished cases to the journal in FILE.h5.parts/ every N cases (default 100; >= 1): a crash "
      "loses at most the cases since the last commit and those in flight")(
      "commit-seconds", po::value<double>()->value_name("T"),
      "... or once the oldest uncommitted case is T seconds old (default 1; 0: every case at once)")(
      "checkpoint-every", po::value<int>()->value_name("N"), "older name of --commit-every (0: 100)")(
      "resume", "run only the cases without an ok record in the journal of FILE.h5.parts/ (same grid required)")(
      "keep-parts", "keep FILE.h5.parts/ after a complete, successful batch")(
      "shard", po::value<std::string>()->value_name("K/N"),
      "run only the cases i with i mod N = K (0 <= K <= N-1, e.g. ${SLURM_ARRAY_TASK_ID}/N under "
      "sbatch --array=0-(N-1)) into a shard file; join the shards with lwr-batch merge")(
      "quiet,q", "no progress bar (it is also off when stderr is not a terminal)")(
      "strict", "any warning fails its case (checks.strict = true in every case; added to the stored grid text)")(
      "allow-start-in-contact",
      "allow cases that start with a link in the obstacle (checks.allow_start_in_contact = true in every case; "
      "added to the stored grid text)")(
      "robot", po::value<std::string>()->value_name("NAME"),
      "model.robot = NAME (model/robots/NAME) or FILE.urdf in every case (added to the stored grid text; "
      "docs/model.md, \"Robots from a URDF\"); a grid may vary model.robot instead")(
      "calibrate-thresholds", po::value<std::string>()->value_name("KIND"),
      "static or dynamic: each case fits its detection thresholds to a collision-free run of its own scenario "
      "before it runs (monitor.calibration = KIND in every case; added to the stored grid text; "
      "docs/design.md sec. 5)")(
      "allow-long",
      "allow cases above the work limits, more than 1e5 control ticks or 1e6 integrator steps at the step bound "
      "(checks.allow_long = true in every case; "
      "added to the stored grid text)")(
      "dry-run", "print the number of cases and the first ones, run nothing");
  return desc;
}

// The shorthand flags as lines of the grid, so that the file's grid_file,
// --resume and merge see them like any fixed option.
std::string flagLines(const po::variables_map& vm) {
  std::string lines;
  if (vm.count("strict")) lines += "strict = true\n";
  if (vm.count("allow-start-in-contact")) lines += "allow_start_in_contact = true\n";
  if (vm.count("allow-long")) lines += "allow_long = true\n";
  std::string text = lines.empty() ? "" : "\n# added by lwr-batch --strict / --allow-start-in-contact\n[checks]\n" + lines;
  if (vm.count("robot")) {
    // A FILE.urdf relative to the working directory, as on lwr-sim's command line.
    std::string robot = vm["robot"].as<std::string>();
    if (lwr::isPathValue("model.robot", robot)) robot = std::filesystem::absolute(robot).lexically_normal().string();
    text += "\n# added by lwr-batch --robot\n[model]\nrobot = " + robot + "\n";
  }
  if (vm.count("calibrate-thresholds")) {
    const std::string kind = vm["calibrate-thresholds"].as<std::string>();
    if (kind != "static" && kind != "dynamic")
      throw lwr::OptionError("--calibrate-thresholds: '" + kind + "' is not allowed; allowed: static, dynamic");
    text += "\n# added by lwr-batch --calibrate-thresholds\n[monitor]\ncalibration = " + kind + "\n";
  }
  return text;
}

// --grid FILE or --study NAME (exactly one is given).
lwr::Grid readGrid(const po::variables_map& vm) {
  const std::string extra = flagLines(vm);
  if (vm.count("grid")) {
    const std::string path = vm["grid"].as<std::string>();
    return extra.empty() ? lwr::loadGridFile(path) : lwr::parseGridText(lwr::readGridFile(path) + extra, path, path);
  }
  const std::string study = vm["study"].as<std::string>();
  return lwr::parseGridText(lwr::builtinStudyText(study) + extra, "study " + study);
}

lwr::BatchOptions readBatchOptions(const po::variables_map& vm) {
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
  for (const char* name : {"checkpoint-every", "commit-every"}) {
    if (!vm.count(name)) continue;
    const int every = vm[name].as<int>();
    const bool old_name = std::string(name) == "checkpoint-every";  // its 0 was "only at the end"
    if (every < (old_name ? 0 : 1))
      throw lwr::OptionError(std::string("--") + name + ": " + std::to_string(every) +
                             " is out of range; allowed: >= " + (old_name ? "0" : "1"));
    options.commit_every = every == 0 ? 100 : static_cast<std::size_t>(every);
  }
  if (vm.count("commit-seconds")) {
    const double t = vm["commit-seconds"].as<double>();
    if (!(t >= 0.0 && t <= 86400.0))
      throw lwr::OptionError("--commit-seconds: " + std::to_string(t) + " is out of range; allowed: [0, 86400] s");
    options.commit_seconds = t;
  }
  options.resume = vm.count("resume") > 0;
  options.keep_parts = vm.count("keep-parts") > 0;
  options.progress = !vm.count("quiet") && ::isatty(STDERR_FILENO);
  return options;
}

void printReport(const lwr::BatchReport& r, const lwr::BatchOptions& options) {
  if (options.shard) std::printf("shard %s: %zu of the grid's ", options.shard->text().c_str(), r.selected);
  std::printf("%zu cases: %zu run, %zu from parts, %zu failed, %zu with warnings (%zu warnings; attribute "
              "warnings of each run); %.1f s with %u jobs (%.2f cases/s); "
              "output %.2f s (%.1f %% of the wall time; CPU %.2f s; %zu journal commits), after the last case %.2f s\n"
              "wrote %s\n",
              r.cases, r.ran, r.reused, r.failed, r.warned, r.warnings, r.wall_s, r.jobs,
              r.wall_s > 0 ? static_cast<double>(r.ran) / r.wall_s : 0.0, r.io_s,
              r.wall_s > 0 ? 100.0 * r.io_s / r.wall_s : 0.0, r.io_cpu_s, r.commits, r.after_last_s,
              options.output.c_str());
  if (r.parts_kept)
    std::printf("parts (journal) kept in %s%s\n", r.parts_dir.c_str(),
                r.failed ? " (--resume reruns the failed cases)" : "");
}

// The files the batch reads, each with the option that names it (checkOutputFile), once each.
std::vector<std::pair<std::string, std::string>> inputFiles(const po::variables_map& vm, const lwr::Grid& grid) {
  std::set<std::pair<std::string, std::string>> files;
  if (vm.count("grid")) files.emplace("--grid", vm["grid"].as<std::string>());
  for (const auto& [option, path] : grid.pathValues())
    files.emplace(option, option == "model.file" && path.empty() ? lwr::defaultModelFile() : path);
  return {files.begin(), files.end()};
}

// --study claims: the scenes first, then their cases as a batch, then the
// analysis of the file (experiments/batch/claims_study.h).
int claimsMain(const po::variables_map& vm, int argc, char** argv) {
  if (vm.count("shard"))
    throw lwr::OptionError("--shard: not available with --study claims (its analysis needs every case in one "
                           "file); allowed: without --shard");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string source = "study claims";
  const std::string text = lwr::claimsStudyText(vm.count("quick") > 0) + flagLines(vm);
  const lwr::ClaimsSettings settings = lwr::claimsSettings(text, source);
  lwr::BatchOptions options = readBatchOptions(vm);
  options.command_line = commandLine(argc, argv);
  if (vm.count("dry-run")) {
    std::printf("up to %zu cases (%s: %zu scenes x the paper's tests 1, 2, 3; the scenes are generated when it "
                "runs), save: %s\n",
                3 * settings.scenes, source.c_str(), settings.scenes,
                options.save == lwr::SaveMode::Series || (options.save == lwr::SaveMode::Auto && 3 * settings.scenes <= 100)
                    ? "series" : "summary");
    return kOk;
  }
  lwr::app::checkOutputFile(options.output, {{"model.file", lwr::defaultModelFile()}});
  // Before minutes of scene generation, the refusal runBatch would give.
  const std::string parts = lwr::partsDirectory(options.output);
  if (!options.resume && std::filesystem::exists(parts))
    throw lwr::OptionError("'" + parts + "' exists (an interrupted batch?): use --resume to finish it, or remove it");
  const unsigned threads = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  const lwr::ClaimsStudy study = lwr::buildClaimsStudy(text, source, threads);
  const lwr::BatchReport r = lwr::runBatch(study.grid, options);
  printReport(r, options);
  const lwr::ClaimsAnalysis a = lwr::finishClaimsStudy(options.output, study.generation);
  lwr::printClaims(stdout, a, study.generation);
  std::printf("wall time %.1f s (scene generation %.1f s, batch %.1f s); wrote /study/claims to %s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              study.generation.generation_wall_s, r.wall_s, options.output.c_str());
  return r.failed ? kRunFailed : kOk;
}

// --study pipeline: the contacts placed first, then their cases as a batch,
// then the analysis of the file (experiments/batch/pipeline_study.h).
int pipelineMain(const po::variables_map& vm, int argc, char** argv) {
  if (vm.count("shard"))
    throw lwr::OptionError("--shard: not available with --study pipeline (its analysis needs every case in one "
                           "file); allowed: without --shard");
  const auto t0 = std::chrono::steady_clock::now();
  const std::string source = "study pipeline";
  const std::string text = lwr::pipelineStudyText(vm.count("quick") > 0) + flagLines(vm);
  lwr::BatchOptions options = readBatchOptions(vm);
  options.command_line = commandLine(argc, argv);
  if (vm.count("dry-run")) {
    const lwr::PipelineSettings s = lwr::pipelineSettings(text, source);
    std::printf("up to %zu cases (%s: 7 links x %zu contacts x %zu noise levels; placed when it runs)\n",
                7 * s.contacts * s.tau_noise.size(), source.c_str(), s.contacts, s.tau_noise.size());
    return kOk;
  }
  lwr::app::checkOutputFile(options.output, {{"model.file", lwr::defaultModelFile()}});
  const lwr::PipelineStudy study = lwr::buildPipelineStudy(text, source);
  const lwr::BatchReport r = lwr::runBatch(study.grid, options);
  printReport(r, options);
  const lwr::PipelineStudyAnalysis a = lwr::finishPipelineStudy(options.output, study.placement);
  lwr::printPipelineStudy(stdout, a, study.placement);
  std::printf("wall time %.1f s (batch %.1f s); wrote /study/pipeline to %s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), r.wall_s,
              options.output.c_str());
  return r.failed ? kRunFailed : kOk;
}

int batchMain(int argc, char** argv) {
  const po::options_description desc = batchOptions();
  const po::variables_map vm = lwr::parseCommandLine(argc, argv, desc);
  if (vm.count("help")) {
    std::cout << "lwr-batch " << LWR_SOFTWARE_VERSION
              << ": a grid of lwr-sim scenarios on all cores, into one HDF5 file.\n"
                 "Exit codes: 0 every case ok, 1 a case failed (recorded with its reason; with --strict: or\n"
                 "warned), 2 bad input (an invalid case, or one that fails its start checks, names the case).\n"
                 "Grid syntax: docs/batch.md. Option names: lwr-sim --help.\n\n"
                 "  lwr-batch --grid FILE|--study NAME [options]\n"
                 "  lwr-batch merge OUT.h5 SHARD.h5...   join the files of --shard 0/N .. N-1/N (merge --help)\n\n"
              << desc << "\n";
    return kOk;
  }
  if (vm.count("grid") == vm.count("study"))
    throw lwr::OptionError("give exactly one of --grid FILE and --study NAME (see --help)");
  if (vm.count("study") && vm["study"].as<std::string>() == lwr::kClaimsStudy) return claimsMain(vm, argc, argv);
  if (vm.count("study") && vm["study"].as<std::string>() == lwr::kPipelineStudy) return pipelineMain(vm, argc, argv);
  if (vm.count("quick")) throw lwr::OptionError("--quick: an option of --study claims and --study pipeline only");
  std::optional<lwr::Shard> shard;
  if (vm.count("shard")) shard = lwr::parseShard(vm["shard"].as<std::string>());
  const lwr::Grid grid = readGrid(vm);
  lwr::BatchOptions options = readBatchOptions(vm);
  options.command_line = commandLine(argc, argv);
  options.shard = shard;
  if (vm.count("dry-run")) {
    printDryRun(grid, options.save, options.shard);
    return kOk;
  }
  lwr::app::checkOutputFile(options.output, inputFiles(vm, grid));
  const lwr::BatchReport r = lwr::runBatch(grid, options);
  printReport(r, options);
  return r.failed ? kRunFailed : kOk;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "merge") return lwr::app::guarded("lwr-batch", mergeMain, argc, argv);
  return lwr::app::guarded("lwr-batch", batchMain, argc, argv);
}
