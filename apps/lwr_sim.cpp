// lwr-sim: the paper's three experiments (runs test1, test2, test3), one of
// them (--test N), one custom scenario (--scenario FILE) or a stored run
// again (--from FILE.h5 --run NAME), to one HDF5 file, with a table of the
// metrics. Options: docs/options.md (lwr-sim --help).
#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "analysis/metrics.h"
#include "apps/app_main.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/hdf5_writer.h"
#include "experiments/io/stored_run.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/threshold_calibration_run.h"
#include "lwr_version.h"

namespace po = boost::program_options;

namespace {

using lwr::app::commandLine;
using lwr::app::kOk;
using lwr::app::kRunFailed;

double metric(const lwr::RunResult& r, const char* name) { return lwr::metricValue(r.metrics, name); }

std::string text(const lwr::RunResult& r, const std::string& name) {
  for (const auto& [k, v] : r.text_metrics)
    if (k == name) return v.empty() ? "-" : v;
  return "-";
}

std::string cell(double v, int digits) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

constexpr double kDeg = 180.0 / M_PI;

// "1.41 j7": a ratio to a joint limit and the joint (metric NAME_joint).
std::string ratioCell(const lwr::RunResult& r, const std::string& name) {
  const double v = metric(r, name.c_str()), j = metric(r, (name + "_joint").c_str());
  if (std::isnan(v)) return "-";
  return cell(v, 2) + (std::isnan(j) ? "" : " j" + cell(j, 0));
}

void printTable(const std::vector<lwr::RunResult>& runs) {
  std::printf("\n%-8s %9s %9s %7s %7s %10s %10s %9s %9s %9s %8s %8s %5s  %s\n", "run", "F_peak/N", "v_imp/m/s", "links",
              "impacts", "e_pos/mm", "e_ori/deg", "relax/s", "abort/s", "rest/s", "q/range", "qd/lim", "warn", "status");
  for (const lwr::RunResult& r : runs) {
    std::printf("%-8s %9.1f %9.2f %7s %7.0f %10.2f %10.2f %9.3f %9.3f %9.3f %8s %8s %5s  %s\n", r.name.c_str(),
                metric(r, "peak_contact_force_N"), metric(r, "impact_speed_m_per_s"), text(r, "links_hit").c_str(),
                metric(r, "num_impacts"), 1e3 * metric(r, "max_position_error_m"),
                metric(r, "max_orientation_error_rad") * kDeg, metric(r, "relax_time_s"), metric(r, "abort_time_s"),
                metric(r, "rest_time_s"), ratioCell(r, "max_joint_position_ratio").c_str(),
                ratioCell(r, "max_joint_speed_ratio").c_str(), cell(metric(r, "num_warnings"), 0).c_str(),
                r.status.text().c_str());
  }
  std::printf("(q/range: max |q - middle| / half-range, 1 at a limit; qd/lim: max |qd| / speed limit; jN: the joint)\n");
}

// Each run's warnings (the run attribute `warnings`, one per line).
void printWarnings(const std::vector<lwr::RunResult>& runs) {
  bool any = false;
  for (const lwr::RunResult& r : runs) {
    const std::string w = text(r, "warnings");
    if (w == "-") continue;
    if (!any) std::printf("\nwarnings (docs/design.md sec. 12):\n");
    any = true;
    std::size_t start = 0;
    while (start <= w.size()) {
      const std::size_t end = std::min(w.find('\n', start), w.size());
      std::printf("  %s: %s\n", r.name.c_str(), w.substr(start, end - start).c_str());
      start = end + 1;
    }
  }
  if (!any) std::printf("\nwarnings: none\n");
}

// The ISO/TS 15066 verdict, one line per run, when some run has a body region
// (docs/schema.md, "ISO/TS 15066 verdict").
void printIso15066(const std::vector<lwr::RunResult>& runs) {
  bool any = false;
  for (const lwr::RunResult& r : runs) any = any || text(r, "iso15066_verdict") != "n/a";
  if (!any) return;
  std::printf("\n");
  for (const lwr::RunResult& r : runs)
    std::printf("%-8s ISO/TS 15066 %s: %s (force %s, pressure %s, energy %s, speed %s with m_R = M/2, %s with the "
                "arm's effective mass; a ratio > 1 fails)\n",
                r.name.c_str(), text(r, "iso15066_region").c_str(), text(r, "iso15066_verdict").c_str(),
                cell(metric(r, "iso15066_force_ratio"), 2).c_str(), cell(metric(r, "iso15066_pressure_ratio"), 2).c_str(),
                cell(metric(r, "iso15066_energy_ratio"), 2).c_str(), cell(metric(r, "iso15066_speed_ratio"), 2).c_str(),
                cell(metric(r, "iso15066_speed_ratio_effective_mass"), 2).c_str());
}

// The collision pipeline's scores against the ground truth (docs/pipeline.md).
void printPipeline(const std::vector<lwr::RunResult>& runs) {
  std::printf("\n%-8s %9s %7s %9s %9s %9s %9s %9s %7s %8s  %s\n", "run", "isolated", "ticks", "F_err50", "F_err90",
              "Ff_err50", "Ff_err90", "p_err/mm", "unseen", "class", "(collision pipeline, docs/pipeline.md)");
  for (const lwr::RunResult& r : runs)
    std::printf("%-8s %9s %7s %9s %9s %9s %9s %9s %7s %8s\n", r.name.c_str(),
                cell(100.0 * metric(r, "isolation_accuracy"), 1).c_str(), cell(metric(r, "isolation_ticks"), 0).c_str(),
                cell(metric(r, "identification_error_median"), 3).c_str(),
                cell(metric(r, "identification_error_p90"), 3).c_str(),
                cell(metric(r, "identification_error_filtered_median"), 3).c_str(),
                cell(metric(r, "identification_error_filtered_p90"), 3).c_str(),
                cell(1e3 * metric(r, "contact_point_error_m"), 1).c_str(),
                cell(metric(r, "unobservable_contact_ticks"), 0).c_str(),
                cell(100.0 * metric(r, "classification_accuracy"), 1).c_str());
  std::printf("(isolated: %% of the detected contact ticks with the true link; F_err: |F_hat - F|/|F| median, 90th "
              "percentile; Ff: against F through the observer's filter; unseen: contact ticks no residual can see; "
              "class: %% of the detected contact ticks classified as labelled, accidental or intentional)\n");
}

// The paper's figures for its three tests (sec. VI), as text ("-" where the
// paper gives no number), each with our value. Its robot model and scene
// differ: compare trends.
struct PaperRow {
  const char* label;
  const char* paper[3];
  std::string (*ours)(const lwr::RunResult&);
};
const PaperRow kPaper[] = {
    {"peak contact force (N)", {"55", "27", "-"}, [](const lwr::RunResult& r) {
       return cell(metric(r, "peak_contact_force_N"), 1); }},
    {"impact speed (m/s)", {"2.3", "1.1", "-"}, [](const lwr::RunResult& r) {
       return cell(metric(r, "impact_speed_m_per_s"), 2); }},
    {"links hit", {"4,5", "4", "4"}, [](const lwr::RunResult& r) { return text(r, "links_hit"); }},
    {"impacts", {"3+1", "3", "2"}, [](const lwr::RunResult& r) { return cell(metric(r, "num_impacts"), 0); }},
    {"max position error (mm)", {"-", "1/20 of test 1", "grows"}, [](const lwr::RunResult& r) {
       return cell(1e3 * metric(r, "max_position_error_m"), 1); }},
    {"max orientation error (deg)", {"~6", "~30", "-"}, [](const lwr::RunResult& r) {
       return cell(metric(r, "max_orientation_error_rad") * kDeg, 1); }},
    {"relax at (s)", {"-", "first impact", "first impact"}, [](const lwr::RunResult& r) {
       return cell(metric(r, "relax_time_s"), 3); }},
    {"abort at (s)", {"-", "-", "~0.35"}, [](const lwr::RunResult& r) { return cell(metric(r, "abort_time_s"), 3); }},
    {"rest after abort (s)", {"-", "-", "~0.09"}, [](const lwr::RunResult& r) {
       return cell(metric(r, "rest_time_s") - metric(r, "abort_time_s"), 3); }},
};

// Our figure next to the paper's, for runs test1..test3.
void printPaperComparison(const std::vector<lwr::RunResult>& runs) {
  std::printf("\n%-28s", "metric");
  for (const lwr::RunResult& r : runs) std::printf(" %12s %14s", r.name.c_str(), "paper");
  std::printf("\n");
  for (const PaperRow& row : kPaper) {
    std::printf("%-28s", row.label);
    for (const lwr::RunResult& r : runs) {
      const int i = r.name.back() - '1';
      std::printf(" %12s %14s", row.ours(r).c_str(), i >= 0 && i < 3 ? row.paper[i] : "-");
    }
    std::printf("\n");
  }
  std::printf("(paper: De Luca & Ferrajoli 2008, sec. VI; its model and scene differ, so compare trends)\n");
}

po::options_description programOptions() {
  po::options_description general("lwr-sim options");
  general.add_options()("help,h", "print this help (every scenario option with its unit, default and range)")(
      "output,o", po::value<std::string>()->value_name("FILE.h5"),
      "HDF5 file to write (default results.h5; written to FILE.tmp, then renamed)")(
      "test", po::value<int>()->value_name("N"), "run only the paper's test N = 1, 2 or 3")(
      "scenario", po::value<std::string>()->value_name("FILE"),
      "run one custom scenario from an INI file instead of the paper's tests")(
      "from", po::value<std::string>()->value_name("FILE.h5"),
      "run again a run stored by lwr-sim or lwr-batch (with --run NAME): the scenario is rebuilt from the run's "
      "attributes (every option of the table; the model files from the copies stored in FILE.h5 when they "
      "changed or are gone, checked by their SHA-256) and the new file holds the same run, bit for bit, unless "
      "scenario options below change it")(
      "run", po::value<std::string>()->value_name("NAME"), "the run of --from FILE.h5 (e.g. test2, case-0003)")(
      "config", po::value<std::string>()->value_name("FILE"), "INI file of options (the command line wins)")(
      "calibrate-thresholds", po::value<std::string>()->value_name("FILE.ini"),
      "instead of the runs: fit the detection thresholds to a collision-free run of the scenario (the first one; "
      "the paper's three share its path) and write them as a [monitor] fragment to FILE.ini (for --config); "
      "the calibration run goes to --output with the fit as attributes calibration.*. Fit: monitor.calibration "
      "(dynamic unless static is given), safety factor monitor.calibration_safety (docs/design.md sec. 5)")(
      "strict", "any warning fails its run (status 'failed: strict: <first warning>', exit 1); the same as "
                "--checks.strict true")(
      "allow-start-in-contact", "allow a link to overlap the obstacle at t = 0 (a pre-loaded contact); the same as "
                                "--checks.allow_start_in_contact true")(
      "allow-long", "allow a run above the work limits (more than 1e5 control ticks or 1e6 integrator steps at its "
                    "step bound); the same as --checks.allow_long true");
  po::options_description all;
  all.add(general).add(lwr::scenarioOptions());
  return all;
}

// What is run, and how: the option combinations that make sense.
struct Plan {
  std::string output = "results.h5";
  std::string scenario_file, from_file, from_run;
  std::string strategy;  // --strategy NAME alone: the paper's path once with it, run NAME
  int test = 0;
  bool paperTests() const { return scenario_file.empty() && from_file.empty() && strategy.empty(); }
};

Plan readPlan(const po::variables_map& merged) {
  Plan p;
  if (merged.count("output")) p.output = merged["output"].as<std::string>();
  if (merged.count("scenario")) lwr::requireRegularFile("--scenario", p.scenario_file = merged["scenario"].as<std::string>());
  if (merged.count("from")) p.from_file = merged["from"].as<std::string>();
  if (lwr::existsNotRegular(p.from_file)) lwr::requireRegularFile("--from", p.from_file);  // missing: loadStoredRun says so
  if (merged.count("run")) p.from_run = merged["run"].as<std::string>();
  if (p.from_file.empty() != p.from_run.empty())
    throw lwr::OptionError("--from FILE.h5 and --run NAME go together: give both or neither");
  if (!p.from_file.empty() && (merged.count("test") || !p.scenario_file.empty()))
    throw lwr::OptionError("--from excludes --test and --scenario");
  if (merged.count("test") && !p.scenario_file.empty()) throw lwr::OptionError("--test and --scenario exclude each other");
  if (merged.count("test")) {
    p.test = merged["test"].as<int>();
    if (p.test < 1 || p.test > 3)
      throw lwr::OptionError("--test: " + std::to_string(p.test) + " is not allowed; allowed: 1, 2, 3");
  }
  // --strategy NAME without --test, --scenario or --from: one run of the
  // paper's path with that strategy, named NAME (docs/design.md sec. 8).
  if (p.paperTests() && p.test == 0 && merged.count("strategy")) p.strategy = merged["strategy"].as<std::string>();
  // The thresholds are what distinguishes the paper's three tests: setting
  // them for all three at once would make them the same experiment.
  if (p.paperTests() && merged.count("name"))
    throw lwr::OptionError("--name: the paper's runs are named test1, test2, test3; allowed with --scenario FILE "
                           "or --strategy NAME");
  if (p.paperTests() && p.test == 0)
    for (const char* name : {"monitor.r_relax", "monitor.r_abort"})
      if (merged.count(name))
        throw lwr::OptionError(std::string("--") + name +
                               " would erase the difference between the paper's three tests; "
                               "use it with --test N, --strategy NAME or --scenario FILE");
  return p;
}

// The scenarios of the plan, with the command line's options applied.
std::vector<lwr::Scenario> scenariosOf(const Plan& p, const po::variables_map& merged, const lwr::StoredRun* stored) {
  std::vector<lwr::Scenario> scenarios;
  if (stored) {
    scenarios = {stored->scenario};
  } else if (!p.scenario_file.empty()) {
    const auto robot = merged.find("model.robot");  // the command line's robot wins over the file's
    scenarios = {lwr::loadScenarioFile(
        p.scenario_file, robot == merged.end() || robot->second.empty() ? "" : robot->second.as<std::string>())};
  } else if (!p.strategy.empty()) {
    scenarios = {lwr::robotScenarioOf(merged)};  // the robot's defaults (docs/options.md)
    scenarios[0].name = p.strategy;  // --name, below, may rename it
  } else {
    scenarios = lwr::paperTests(lwr::robotScenarioOf(merged));
    if (p.test > 0) scenarios = {scenarios[static_cast<std::size_t>(p.test - 1)]};
  }
  for (lwr::Scenario& s : scenarios) {
    const std::string name = s.name;
    lwr::applyOptions(merged, s);
    if (p.paperTests()) s.name = name;  // the paper's runs keep their names
    if (merged.count("strict")) s.checks.strict = true;
    if (merged.count("allow-start-in-contact")) s.checks.allow_start_in_contact = true;
    if (merged.count("allow-long")) s.checks.allow_long = true;
    lwr::validateScenario(s);
    lwr::checkWorkEstimate(s);  // before any run (runScenario checks it again)
  }
  return scenarios;
}

// The files a run reads, each with the option that names it (checkOutputFile).
std::vector<std::pair<std::string, std::string>> inputFiles(const Plan& p, const po::variables_map& merged,
                                                            const std::vector<lwr::Scenario>& scenarios) {
  std::vector<std::pair<std::string, std::string>> files = {{"--scenario", p.scenario_file}, {"--from", p.from_file}};
  if (merged.count("config")) files.emplace_back("--config", merged["config"].as<std::string>());
  for (const lwr::Scenario& s : scenarios) {
    files.emplace_back("--model.file", s.model.file.empty() ? lwr::defaultModelFile() : s.model.file);
    files.emplace_back("--model.controller_file", s.model.controller_file);
  }
  return files;
}

// --calibrate-thresholds FILE.ini: the fit of the first scenario, its fragment
// to FILE.ini and the calibration run (with the attributes calibration.*) to
// the output file.
int writeCalibration(const std::string& ini, const std::string& output, lwr::Scenario sc, const std::string& cmd) {
  if (sc.monitor.calibration == "off") sc.monitor.calibration = "dynamic";
  const lwr::Calibration cal = lwr::calibrateThresholds(sc, lwr::loadScenarioModel(sc), lwr::loadControllerModel(sc));
  std::fprintf(stderr, "lwr-sim: calibration run of %s ...\n", sc.name.c_str());
  lwr::RunResult run = lwr::runScenario(lwr::calibrationScenario(sc));  // the same record, with its metrics
  lwr::addCalibrationAttributes(cal.fit, run);
  lwr::writeRunsToHdf5(output, {run}, {cmd, ""}, {});
  const std::string fragment = lwr::calibrationFragment(cal);
  lwr::writeTextDurably(ini, fragment);
  std::printf("%s\nwrote %s and %s\n", fragment.c_str(), ini.c_str(), output.c_str());
  return run.status.ok() ? kOk : kRunFailed;
}

int simMain(int argc, char** argv) {
  const po::options_description all = programOptions();
  const po::variables_map vm = lwr::parseCommandLine(argc, argv, all);
  if (vm.count("help")) {
    std::cout << "lwr-sim " << LWR_SOFTWARE_VERSION
              << ": De Luca & Ferrajoli (IROS 2008), collision detection and reaction of a 7R arm.\n"
                 "Runs the paper's three tests (test1, test2, test3) unless --test, --scenario, --from or --strategy\n"
                 "is given; every scenario option below overrides that parameter in each run. SI units; joints 1..7.\n"
                 "  lwr-sim --strategy NAME   runs the paper's path once with that strategy, as run NAME\n"
                 "  (with --test N: test N with that strategy, as run testN).\n"
                 "Before a run: start checks (q_initial inside the limits, no link in the obstacle, the line\n"
                 "reachable), exit 2 naming the option; after it, its warnings (joint limits, speed, saturation,\n"
                 "task not completed, contacts between ticks, settings that do nothing): docs/design.md sec. 12.\n"
                 "  lwr-sim --from FILE.h5 --run NAME   runs a stored run again from its parameters into a new\n"
                 "  file (-o): the same datasets and attributes, bit for bit (provenance aside).\n"
                 "Exit codes: 0 success, 1 a run failed (with --strict: or warned), 2 bad input (no output file\n"
                 "is written).\n\n"
              << all << "\n";
    return kOk;
  }
  po::variables_map merged = vm;
  if (vm.count("config")) {
    lwr::requireRegularFile("--config", vm["config"].as<std::string>());
    lwr::storeConfigFile(vm["config"].as<std::string>(), all, merged);
  }
  const Plan plan = readPlan(merged);
  std::optional<lwr::StoredRun> stored;
  if (!plan.from_file.empty()) stored = lwr::loadStoredRun(plan.from_file, plan.from_run);
  if (stored)
    for (const std::string& note : stored->notes) std::fprintf(stderr, "lwr-sim: note: %s\n", note.c_str());
  const std::vector<lwr::Scenario> scenarios = scenariosOf(plan, merged, stored ? &*stored : nullptr);
  auto inputs = inputFiles(plan, merged, scenarios);
  lwr::app::checkOutputFile(plan.output, inputs);
  if (merged.count("calibrate-thresholds")) {
    const std::string ini = merged["calibrate-thresholds"].as<std::string>();
    inputs.emplace_back("--output", plan.output);
    lwr::app::checkOutputFile(ini, inputs, "--calibrate-thresholds");
    return writeCalibration(ini, plan.output, scenarios.front(), commandLine(argc, argv));
  }

  std::vector<lwr::RunResult> runs;
  for (const lwr::Scenario& s : scenarios) {
    std::fprintf(stderr, "lwr-sim: running %s ...\n", s.name.c_str());
    runs.push_back(lwr::runScenario(s));
    if (stored) lwr::addStoredParameters(*stored, runs.back());
  }
  lwr::writeRunsToHdf5(plan.output, runs, {commandLine(argc, argv), ""}, {});
  printTable(runs);
  printWarnings(runs);
  printIso15066(runs);
  printPipeline(runs);
  if (plan.paperTests() && plan.test == 0) printPaperComparison(runs);
  std::printf("\nwrote %s\n", plan.output.c_str());
  for (const lwr::RunResult& r : runs)
    if (!r.status.ok()) return kRunFailed;
  return kOk;
}

}  // namespace

int main(int argc, char** argv) { return lwr::app::guarded("lwr-sim", simMain, argc, argv); }
