#pragma once
// Scenario options: the command line, the INI files and the HDF5 run
// attributes, all driven by the one table in docs/options.md (generated into
// the build tree by cmake/gen_options.py). docs/design.md sec. 8 is the contract.
//
// Typical program (command line > --config file > --scenario file > defaults):
//
//   auto desc = lwr::scenarioOptions();
//   desc.add_options()("help", "...")("config", po::value<std::string>(), "...");
//   auto vm = lwr::parseCommandLine(argc, argv, desc);       // OptionError: exit 2
//   if (vm.count("config")) lwr::storeConfigFile(vm["config"].as<std::string>(), desc, vm);
//   lwr::Scenario s = vm.count("scenario") ? lwr::loadScenarioFile(...) : lwr::Scenario{};
//   lwr::applyOptions(vm, s);
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <boost/program_options/options_description.hpp>
#include <boost/program_options/variables_map.hpp>

#include "analysis/run_result.h"
#include "experiments/scenario/option_error.h"  // OptionError: bad input
#include "experiments/scenario/scenario.h"

namespace lwr {

enum class OptionType { Double, Int, Bool, String, DoubleVector };

// One row of docs/options.md. Ranges apply to each element of a vector.
struct OptionSpec {
  const char* name;          // dotted, e.g. "obstacle.stiffness"
  OptionType type;
  int count;                 // DoubleVector: number of values; 0 otherwise
  bool broadcast;            // DoubleVector: one value may stand for all `count`
  const char* unit;          // SI; "-" when dimensionless
  const char* default_text;  // as written in the table; the generated field default
  const char* range_text;    // as written in the table, quoted in messages
  double min, max;           // Double, Int, DoubleVector
  bool min_inclusive, max_inclusive;
  bool nonzero;              // DoubleVector: not all zero; String: non-empty
  const char* choices;       // String: "a|b|c", or "" for any string
  const char* description;
  const char* role;          // controller | environment | numerics | report (docs/options.md, "Columns")
};

// Every option, in table order.
const std::vector<OptionSpec>& optionTable();
// The row named `name`, or nullptr.
const OptionSpec* findOption(const std::string& name);

// Every table option, as a string-valued option without a default (so that
// the variables_map holds only what was given); the help text carries the
// unit, default and allowed range. Apps add their own options to it.
boost::program_options::options_description scenarioOptions();

// Parses argv against desc with the full names only (no abbreviations). Boost's
// errors (unknown option, missing value, repeated option) become OptionError.
boost::program_options::variables_map parseCommandLine(
    int argc, const char* const argv[], const boost::program_options::options_description& desc);

// Options whose value is a file path (docs/options.md, "Syntax"): in an INI
// file (--scenario, --config, grid files) a relative path is relative to
// that file's folder; on the command line, to the working directory.
bool isPathOption(const std::string& name);
// isPathOption, or model.robot naming a FILE.urdf (a NAME is not a path).
bool isPathValue(const std::string& name, const std::string& value);
// `value` resolved against the folder of `ini_path` (as given, so relative to
// the working directory when ini_path is); empty and absolute paths as they are.
std::string resolveIniPath(const std::string& value, const std::string& ini_path);

// Reads an INI file (Boost.Program_options config-file syntax) into vm; what vm
// already holds (the command line) wins. Keys must be options of desc; values
// of table options are checked here, so errors name the file and line; path
// options are resolved (isPathOption). vm also records which line set each
// option, so that applyOptions names "FILE:LINE: option" in its messages.
void storeConfigFile(const std::string& ini_path, const boost::program_options::options_description& desc,
                     boost::program_options::variables_map& vm);

// Sets every table option that vm holds and was not defaulted, checks that
// the model files it names load (as the runner will load them), then
// validateScenario(s). Errors name the option as `--name`, or as
// "FILE:LINE: name" when an INI file set it (storeConfigFile).
void applyOptions(const boost::program_options::variables_map& vm, Scenario& s);

// A default Scenario overridden by an INI file of table options, validated.
// With model.robot (`robot`, as the caller's command line names it, else the
// file's own), the defaults are the robot's (robotScenario,
// experiments/scenario/robot_defaults.h) and the file's values go on top.
Scenario loadScenarioFile(const std::string& ini_path, const std::string& robot = "");

// robotScenario of the model.robot that vm holds (the command line or a
// --config file), or the built-in defaults; errors name where it was set.
Scenario robotScenarioOf(const boost::program_options::variables_map& vm);

// Sets one option from its text (as on the command line), without the
// cross-field checks of validateScenario; for grid runners.
void setOption(Scenario& s, const std::string& name, const std::string& value_text);

// Parses a value of `spec` (vectors comma-separated; a broadcast vector given
// one value comes back with `count` values; bool as 0/1). `where` prefixes the
// message of the OptionError, e.g. "--obstacle.stiffness".
AttributeValue parseOptionValue(const OptionSpec& spec, const std::string& text, const std::string& where);

// Checks every field against its table range and the rules between fields
// (max step within one control period, ...), and normalises the direction.
void validateScenario(Scenario& s);

// The work a run asks for, known before it starts: its control ticks
// (total time x control.rate) and the fewest integrator steps its step bound
// allows (total time / the effective integrator.max_step).
struct WorkEstimate {
  double ticks = 0.0;
  double step_bound = 0.0;
};
inline constexpr double kMaxTicks = 1e5;        // 100 s at 1 kHz; the paper's scene: 1100
inline constexpr double kMaxStepBound = 1e6;    // with integrator.max_step 1e-6 s: 1.1e6 on that scene
inline constexpr double kMinMaxStep_s = 1e-7;   // the floor of integrator.max_step (validateScenario)
WorkEstimate workEstimate(const Scenario& s);
// Above kMaxTicks or kMaxStepBound without checks.allow_long: OptionError
// naming the options, the estimate, the limit and --allow-long. Called with
// the start checks (before a run, for every case of a grid), not by
// validateScenario, so that --allow-long given after the options still counts.
void checkWorkEstimate(const Scenario& s);

// Every option's name and value, in table order, SI as stored: bool as 0/1,
// vectors as std::vector<double>. These are the HDF5 run attributes.
std::vector<std::pair<std::string, AttributeValue>> scenarioAttributes(const Scenario& s);

}  // namespace lwr
