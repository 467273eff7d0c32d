// lwr-sim: the paper's three experiments (runs test1, test2, test3), one of
// them (--test N), or one custom scenario (--scenario FILE), to one HDF5 file,
// with a table of the metrics. Command line, INI config (--config) and
// scenario options: design.md sec. 8 and docs/options.md.
#include <boost/program_options.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "apps/app_main.h"
#include "experiments/io/hdf5_writer.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"
#include "lwr_version.h"

namespace po = boost::program_options;

namespace {


double metric(const lwr::RunResult& r, const std::string& name) {
  for (const auto& [k, v] : r.metrics)
    if (k == name) return v;
  return std::nan("");
}

std::string text(const lwr::RunResult& r, const std::string& name) {
  for (const auto& [k, v] : r.text_metrics)
    if (k == name) return v.empty() ? "-" : v;
  return "-";
}

void printTable(const std::vector<lwr::RunResult>& runs) {
  std::printf("\n%-8s %9s %9s %7s %7s %10s %10s %9s %9s %9s  %s\n", "run", "F_peak/N", "v_imp/m/s", "links",
              "impacts", "e_pos/mm", "e_ori/deg", "relax/s", "abort/s", "rest/s", "status");
  for (const lwr::RunResult& r : runs) {
    std::printf("%-8s %9.1f %9.2f %7s %7.0f %10.2f %10.2f %9.3f %9.3f %9.3f  %s\n", r.name.c_str(),
                metric(r, "peak_contact_force_N"), metric(r, "impact_speed_m_per_s"), text(r, "links_hit").c_str(),
                metric(r, "num_impacts"), 1e3 * metric(r, "max_position_error_m"),
                metric(r, "max_orientation_error_rad") * 180.0 / M_PI, metric(r, "relax_time_s"),
                metric(r, "abort_time_s"), metric(r, "rest_time_s"), r.status.text().c_str());
  }
}

// The paper's figures for its three tests (sec. VI), as text ("-" where the
// paper gives no number). Its robot model and scene differ: compare trends.
struct PaperRow {
  const char* metric;
  const char* test[3];
};
const PaperRow kPaper[] = {
    {"peak contact force (N)", {"55", "27", "-"}},
    {"impact speed (m/s)", {"2.3", "1.1", "-"}},
    {"links hit", {"4,5", "4", "4"}},
    {"impacts", {"3+1", "3", "2"}},
    {"max position error (mm)", {"-", "1/20 of test 1", "grows"}},
    {"max orientation error (deg)", {"~6", "~30", "-"}},
    {"relax at (s)", {"-", "first impact", "first impact"}},
    {"abort at (s)", {"-", "-", "~0.35"}},
    {"rest after abort (s)", {"-", "-", "~0.09"}},
};

std::string cell(double v, int digits) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Our figure next to the paper's, for runs test1..test3.
void printPaperComparison(const std::vector<lwr::RunResult>& runs) {
  std::printf("\n%-28s", "metric");
  for (const lwr::RunResult& r : runs) std::printf(" %12s %14s", r.name.c_str(), "paper");
  std::printf("\n");
  for (const PaperRow& row : kPaper) {
    std::printf("%-28s", row.metric);
    for (const lwr::RunResult& r : runs) {
      const int i = r.name.back() - '1';
      std::string ours;
      const std::string m = row.metric;
      if (m.rfind("peak", 0) == 0) ours = cell(metric(r, "peak_contact_force_N"), 1);
      else if (m.rfind("impact speed", 0) == 0) ours = cell(metric(r, "impact_speed_m_per_s"), 2);
      else if (m.rfind("links", 0) == 0) ours = text(r, "links_hit");
      else if (m.rfind("impacts", 0) == 0) ours = cell(metric(r, "num_impacts"), 0);
      else if (m.rfind("max position", 0) == 0) ours = cell(1e3 * metric(r, "max_position_error_m"), 1);
      else if (m.rfind("max orientation", 0) == 0) ours = cell(metric(r, "max_orientation_error_rad") * 180.0 / M_PI, 1);
      else if (m.rfind("relax", 0) == 0) ours = cell(metric(r, "relax_time_s"), 3);
      else if (m.rfind("abort", 0) == 0) ours = cell(metric(r, "abort_time_s"), 3);
      else ours = cell(metric(r, "rest_time_s") - metric(r, "abort_time_s"), 3);
      std::printf(" %12s %14s", ours.c_str(), i >= 0 && i < 3 ? row.test[i] : "-");
    }
    std::printf("\n");
  }
  std::printf("(paper: De Luca & Ferrajoli 2008, sec. VI; its model and scene differ, so compare trends)\n");
}

using lwr::app::commandLine;
using lwr::app::kBadInput;
using lwr::app::kOk;
using lwr::app::kRunFailed;

int simMain(int argc, char** argv) {
  po::options_description general("lwr-sim options");
  std::string output = "results.h5", scenario_file, config_file;
  int test = 0;
  general.add_options()("help,h", "print this help (every scenario option with its unit, default and range)")(
      "output,o", po::value<std::string>()->value_name("FILE.h5"),
      "HDF5 file to write (default results.h5; written to FILE.tmp, then renamed)")(
      "test", po::value<int>()->value_name("N"), "run only the paper's test N = 1, 2 or 3")(
      "scenario", po::value<std::string>()->value_name("FILE"),
      "run one custom scenario from an INI file instead of the paper's tests")(
      "config", po::value<std::string>()->value_name("FILE"), "INI file of options (the command line wins)");
  po::options_description all;
  all.add(general).add(lwr::scenarioOptions());
  const po::variables_map vm = lwr::parseCommandLine(argc, argv, all);
  if (vm.count("help")) {
    std::cout << "lwr-sim " << LWR_SOFTWARE_VERSION
              << ": De Luca & Ferrajoli (IROS 2008), collision detection and reaction of a 7R arm.\n"
                 "Runs the paper's three tests (test1, test2, test3) unless --test or --scenario is given;\n"
                 "every scenario option below overrides that parameter in each run. SI units; joints 1..7.\n"
                 "Exit codes: 0 success, 1 a run failed, 2 bad input (no output file is written).\n\n"
              << all << "\n";
    return kOk;
  }
  po::variables_map merged = vm;
  if (vm.count("config")) {
    config_file = vm["config"].as<std::string>();
    lwr::storeConfigFile(config_file, all, merged);
  }
  if (merged.count("output")) output = merged["output"].as<std::string>();
  if (merged.count("scenario")) scenario_file = merged["scenario"].as<std::string>();
  if (merged.count("test") && !scenario_file.empty())
    throw lwr::OptionError("--test and --scenario exclude each other");
  if (merged.count("test")) {
    test = merged["test"].as<int>();
    if (test < 1 || test > 3) throw lwr::OptionError("--test: " + std::to_string(test) + " is not allowed; allowed: 1, 2, 3");
  }
  // The thresholds are what distinguishes the paper's three tests: setting
  // them for all three at once would make them the same experiment.
  if (scenario_file.empty() && merged.count("name"))
    throw lwr::OptionError("--name: the paper's runs are named test1, test2, test3; allowed with --scenario FILE");
  if (scenario_file.empty() && test == 0)
    for (const char* name : {"monitor.r_relax", "monitor.r_abort", "strategy"})
      if (merged.count(name))
        throw lwr::OptionError(std::string("--") + name +
                               " would erase the difference between the paper's three tests; "
                               "use it with --test N or --scenario FILE");
  std::vector<lwr::Scenario> scenarios;
  if (!scenario_file.empty()) {
    scenarios.push_back(lwr::loadScenarioFile(scenario_file));
  } else {
    scenarios = lwr::paperTests(lwr::Scenario{});
    if (test > 0) scenarios = {scenarios[test - 1]};
  }
  for (lwr::Scenario& s : scenarios) {
    const std::string name = s.name;
    lwr::applyOptions(merged, s);
    if (scenario_file.empty()) s.name = name;  // the paper's runs keep their names
    lwr::validateScenario(s);
  }
  const std::filesystem::path out_dir = std::filesystem::absolute(output).parent_path();
  if (!std::filesystem::is_directory(out_dir))
    throw lwr::OptionError("--output: directory '" + out_dir.string() + "' does not exist");

  std::vector<lwr::RunResult> runs;
  for (const lwr::Scenario& s : scenarios) {
    std::fprintf(stderr, "lwr-sim: running %s ...\n", s.name.c_str());
    runs.push_back(lwr::runScenario(s));
  }
  lwr::writeRunsToHdf5(output, runs, {commandLine(argc, argv), ""}, {});
  printTable(runs);
  if (scenario_file.empty() && test == 0) printPaperComparison(runs);
  std::printf("\nwrote %s\n", output.c_str());
  for (const lwr::RunResult& r : runs)
    if (!r.status.ok()) return kRunFailed;
  return kOk;
}

}  // namespace

int main(int argc, char** argv) { return lwr::app::guarded("lwr-sim", simMain, argc, argv); }
