// Scenario options (experiments/scenario/options.h): the table of docs/options.md, the
// command line, INI files, the HDF5 attributes and the error messages that
// docs/design.md sec. 8 promises (option or file:line, and the allowed range).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "experiments/scenario/options.h"

namespace po = boost::program_options;

namespace {

// Parses a command line (without the program name) into a default Scenario.
lwr::Scenario fromArgs(std::vector<std::string> args, const lwr::Scenario& base = lwr::Scenario{}) {
  args.insert(args.begin(), "lwr-sim");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  const po::options_description desc = lwr::scenarioOptions();
  const po::variables_map vm = lwr::parseCommandLine(static_cast<int>(argv.size()), argv.data(), desc);
  lwr::Scenario s = base;
  lwr::applyOptions(vm, s);
  return s;
}

// The message of the OptionError that `f` throws ("" when none is thrown).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const lwr::OptionError& e) {
    return e.what();
  }
  return "";
}

std::string argsError(const std::vector<std::string>& args) {
  return errorOf([&] { fromArgs(args); });
}

// A temporary INI file, removed at the end of the test.
class TempIni {
 public:
  // The process id keeps parallel CTest processes (one per test) apart.
  explicit TempIni(const std::string& text)
      : path_(testing::TempDir() + "lwr_options_" + std::to_string(::getpid()) + "_" + name() + ".ini") {
    std::ofstream(path_) << text;
  }
  ~TempIni() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  static std::string name() {
    static int n = 0;
    return std::to_string(++n);
  }
  std::string path_;
};

void expectContainsAll(const std::string& message, std::initializer_list<const char*> parts) {
  EXPECT_FALSE(message.empty()) << "no OptionError thrown";
  for (const char* part : parts) EXPECT_NE(message.find(part), std::string::npos) << message << "\n  lacks: " << part;
}

void expectSameAttributes(const lwr::Scenario& a, const lwr::Scenario& b) {
  const auto attrs_a = lwr::scenarioAttributes(a);
  const auto attrs_b = lwr::scenarioAttributes(b);
  ASSERT_EQ(attrs_a.size(), attrs_b.size());
  for (std::size_t i = 0; i < attrs_a.size(); ++i) {
    EXPECT_EQ(attrs_a[i].first, attrs_b[i].first);
    EXPECT_TRUE(attrs_a[i].second == attrs_b[i].second) << "option " << attrs_a[i].first << " differs";
  }
}

}  // namespace

// --- the table -------------------------------------------------------------

// That every row reaches exactly one field of its type, and no field lacks a
// row: test_option_sections.cpp.

TEST(OptionTable, HasTheContractNames) {
  for (const char* name : {"name", "integrator", "obstacle.stiffness", "obstacle.center", "control.K_V0",
                           "trajectory.ramp_fraction", "integrator.max_step"})
    EXPECT_NE(lwr::findOption(name), nullptr) << name;
  EXPECT_EQ(lwr::findOption("obstacle.stiffnes"), nullptr);
  EXPECT_STREQ(lwr::findOption("obstacle.stiffness")->unit, "N/m^n");
  EXPECT_EQ(lwr::findOption("obstacle.center")->count, 3);
}

TEST(OptionTable, EveryRowsDefaultParsesAndEqualsTheStructDefault) {
  // Applying a row's documented default to a default Scenario changes nothing
  // exactly when the docs and the generated section defaults agree.
  const lwr::Scenario defaults;
  for (const lwr::OptionSpec& spec : lwr::optionTable()) {
    lwr::Scenario s;
    ASSERT_NO_THROW(lwr::setOption(s, spec.name, spec.default_text)) << spec.name;
    const auto expected = lwr::scenarioAttributes(defaults);
    const auto actual = lwr::scenarioAttributes(s);
    for (std::size_t i = 0; i < actual.size(); ++i)
      EXPECT_TRUE(actual[i].second == expected[i].second)
          << spec.name << " = " << spec.default_text << " in docs/options.md differs from the generated struct default";
  }
}

TEST(OptionTable, AttributesNameEveryOptionInTableOrder) {
  const auto attributes = lwr::scenarioAttributes(lwr::Scenario{});
  ASSERT_EQ(attributes.size(), lwr::optionTable().size());
  for (std::size_t i = 0; i < attributes.size(); ++i) EXPECT_EQ(attributes[i].first, lwr::optionTable()[i].name);
}

TEST(OptionTable, AttributesAreSiAsStored) {
  const auto attributes = lwr::scenarioAttributes(lwr::Scenario{});
  auto value = [&](const std::string& name) {
    for (const auto& [n, v] : attributes)
      if (n == name) return v;
    ADD_FAILURE() << name << " missing";
    return lwr::AttributeValue{};
  };
  EXPECT_EQ(std::get<double>(value("obstacle.stiffness")), 1e4);
  EXPECT_EQ(std::get<double>(value("obstacle.enabled")), 1.0);  // bool as 0/1
  EXPECT_EQ(std::get<std::string>(value("integrator")), "rk-merson");
  const lwr::Vec3 c = lwr::Scenario{}.obstacle.center;
  EXPECT_EQ(std::get<std::vector<double>>(value("obstacle.center")), (std::vector<double>{c.x(), c.y(), c.z()}));
  EXPECT_EQ(std::get<std::vector<double>>(value("control.K_V0")).size(), 7u);
}

TEST(OptionTable, HelpShowsUnitDefaultAndRange) {
  std::ostringstream help;
  help << lwr::scenarioOptions();
  // Words only: where the lines wrap depends on the longest option name.
  std::string text;
  for (const char c : help.str())
    if (!(c == ' ' || c == '\n') || (!text.empty() && text.back() != ' ')) text += c == '\n' ? ' ' : c;
  expectContainsAll(text, {"--obstacle.stiffness", "[N/m^n]", "default 1e4", "allowed: > 0",
                           "rk-merson | rk3 | verlet | cpodes", "3 comma-separated values"});
}

// --- defaults -------------------------------------------------------------------

TEST(Options, NoOptionsGiveTheDefaultScenario) { expectSameAttributes(fromArgs({}), lwr::Scenario{}); }

TEST(Options, DefaultedValuesDoNotOverride) {
  // An app that registers a default_value must not reset a scenario file's value.
  po::options_description desc;
  desc.add_options()("obstacle.radius", po::value<std::string>()->default_value("0.5"), "");
  po::variables_map vm;
  const char* argv[] = {"app"};
  po::store(po::parse_command_line(1, argv, desc), vm);
  lwr::Scenario s;
  s.obstacle.radius = 0.07;
  lwr::applyOptions(vm, s);
  EXPECT_EQ(s.obstacle.radius, 0.07);
}

// --- the command line sets each type ------------------------------------------------

TEST(Options, CommandLineSetsADouble) {
  EXPECT_EQ(fromArgs({"--obstacle.stiffness", "2e4"}).obstacle.stiffness, 2e4);
  EXPECT_EQ(fromArgs({"--obstacle.stiffness=3.5e3"}).obstacle.stiffness, 3.5e3);
  EXPECT_EQ(fromArgs({"--trajectory.ramp_fraction", "0.5"}).trajectory.ramp_fraction, 0.5);
}

TEST(Options, CommandLineSetsAVector) {
  const lwr::Scenario s = fromArgs({"--obstacle.center", "0.5,-0.1,0.8"});
  EXPECT_EQ(s.obstacle.center, lwr::Vec3(0.5, -0.1, 0.8));
  const lwr::Scenario q = fromArgs({"--trajectory.q_initial=-0.1,0.5,0,-1.4,0,1.1,0.2"});
  EXPECT_EQ(q.trajectory.q_initial[0], -0.1);
  EXPECT_EQ(q.trajectory.q_initial[6], 0.2);
  // A leading '-' after a space is a value, not an option.
  EXPECT_EQ(fromArgs({"--trajectory.q_initial", "-0.1,0.5,0,-1.4,0,1.1,0.2"}).trajectory.q_initial, q.trajectory.q_initial);
  EXPECT_EQ(fromArgs({"--obstacle.center", " 0.5, -0.1, 0.8"}).obstacle.center, s.obstacle.center);
}

TEST(Options, ABroadcastVectorTakesOneValueForAll) {
  EXPECT_EQ(fromArgs({"--control.K_V0", "12"}).control.K_V0, lwr::Vec7::Constant(12.0));
  const lwr::Scenario s = fromArgs({"--control.K_V0", "1,2,3,4,5,6,7"});
  EXPECT_EQ(s.control.K_V0[3], 4.0);
}

TEST(Options, CommandLineSetsABool) {
  EXPECT_FALSE(fromArgs({"--obstacle.enabled", "false"}).obstacle.enabled);
  EXPECT_FALSE(fromArgs({"--control.saturation=0"}).control.saturation);
  EXPECT_TRUE(fromArgs({"--control.saturation", "Yes"}).control.saturation);
}

TEST(Options, CommandLineSetsAStringChoice) {
  EXPECT_EQ(fromArgs({"--integrator", "cpodes"}).integrator.kind, "cpodes");
  EXPECT_EQ(fromArgs({"--plant.rotor_model", "constrained"}).plant.rotor_model, "constrained");
  EXPECT_EQ(fromArgs({"--name", "stiff_obstacle"}).name, "stiff_obstacle");
}

TEST(Options, DirectionIsNormalised) {
  const lwr::Scenario s = fromArgs({"--trajectory.direction", "3,4,0"});
  EXPECT_NEAR(s.trajectory.direction.x(), 0.6, 1e-15);
  EXPECT_NEAR(s.trajectory.direction.y(), 0.8, 1e-15);
}

TEST(Options, AnIntOptionParsesIntegersOnly) {
  // A synthetic spec, so the rules are checked apart from the table's own int options.
  const lwr::OptionSpec spec{"test.count", lwr::OptionType::Int, 0, false, "-", "3", "[1, 10]", 1.0, 10.0,
                             true, true, false, "", "test", "numerics"};
  EXPECT_EQ(std::get<double>(lwr::parseOptionValue(spec, "7", "--test.count")), 7.0);
  expectContainsAll(errorOf([&] { lwr::parseOptionValue(spec, "2.5", "--test.count"); }),
                    {"--test.count", "2.5 is not an integer", "[1, 10]"});
  expectContainsAll(errorOf([&] { lwr::parseOptionValue(spec, "11", "--test.count"); }), {"out of range"});
}

// --- INI files and precedence --------------------------------------------------------

TEST(Options, ScenarioFileSetsValues) {
  TempIni ini(
      "# a custom scenario\n"
      "name = soft\n"
      "integrator = rk3   # comment after a value\n"
      "\n"
      "[obstacle]\n"
      "stiffness = 2.5e3\n"
      "center = 0.4, 0.1, 0.7\n"
      "enabled = on\n"
      "[control]\n"
      "K_V0 = 5\n");
  const lwr::Scenario s = lwr::loadScenarioFile(ini.path());
  EXPECT_EQ(s.name, "soft");
  EXPECT_EQ(s.integrator.kind, "rk3");
  EXPECT_EQ(s.obstacle.stiffness, 2.5e3);
  EXPECT_EQ(s.obstacle.center, lwr::Vec3(0.4, 0.1, 0.7));
  EXPECT_TRUE(s.obstacle.enabled);
  EXPECT_EQ(s.control.K_V0, lwr::Vec7::Constant(5.0));
  EXPECT_EQ(s.obstacle.radius, lwr::Scenario{}.obstacle.radius);  // untouched
}

TEST(Options, CommandLineWinsOverConfigWhichWinsOverScenarioFile) {
  TempIni scenario("[obstacle]\nstiffness = 1000\nradius = 0.05\ndamping = 0.2\n");
  TempIni config("[obstacle]\nstiffness = 2000\nradius = 0.06\n");
  const lwr::Scenario base = lwr::loadScenarioFile(scenario.path());

  const char* argv[] = {"lwr-sim", "--obstacle.stiffness", "3000"};
  const po::options_description desc = lwr::scenarioOptions();
  po::variables_map vm = lwr::parseCommandLine(3, argv, desc);
  lwr::storeConfigFile(config.path(), desc, vm);
  lwr::Scenario s = base;
  lwr::applyOptions(vm, s);

  EXPECT_EQ(s.obstacle.stiffness, 3000.0);  // command line
  EXPECT_EQ(s.obstacle.radius, 0.06);              // config
  EXPECT_EQ(s.obstacle.damping, 0.2);        // scenario file
  EXPECT_EQ(s.obstacle.exponent, 1.0);               // default
}

TEST(Options, ConfigFileMayHoldTheAppsOwnOptions) {
  TempIni config("output = study.h5\n[obstacle]\nradius = 0.06\n");
  po::options_description desc = lwr::scenarioOptions();
  desc.add_options()("output", po::value<std::string>(), "HDF5 file");
  const char* argv[] = {"lwr-sim"};
  po::variables_map vm = lwr::parseCommandLine(1, argv, desc);
  lwr::storeConfigFile(config.path(), desc, vm);
  EXPECT_EQ(vm["output"].as<std::string>(), "study.h5");
}

// --- bad input: OptionError names the option (or file:line) and the range --------------

TEST(OptionErrors, NegativeStiffness) {
  expectContainsAll(argsError({"--obstacle.stiffness", "-5"}),
                    {"--obstacle.stiffness: -5 is out of range; allowed: > 0 (N/m^n)"});
  expectContainsAll(argsError({"--obstacle.stiffness=-5"}), {"--obstacle.stiffness", "-5", "> 0"});
}

TEST(OptionErrors, NotFiniteOrNotANumber) {
  expectContainsAll(argsError({"--obstacle.radius", "1e999"}), {"--obstacle.radius", "beyond the range of a double"});
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity"})
    expectContainsAll(argsError({"--obstacle.radius", bad}), {"--obstacle.radius", "not a finite number", "> 0 (m)"});
  for (const char* bad : {"abc", "1.5m", "0x10", "", "1_000"})
    expectContainsAll(argsError({"--obstacle.radius", bad}), {"--obstacle.radius", "is not a number"});
  expectContainsAll(argsError({"--obstacle.center", "0.4,nan,0.7"}),
                    {"--obstacle.center", "value 2", "not a finite number"});
}

TEST(OptionErrors, WrongVectorCount) {
  expectContainsAll(argsError({"--obstacle.center", "0.4,0"}),
                    {"--obstacle.center", "got 2 values", "3 comma-separated values", "(m)"});
  expectContainsAll(argsError({"--control.K_V0", "1,2,3"}), {"--control.K_V0", "got 3", "1 or 7"});
  expectContainsAll(argsError({"--obstacle.center", "0.4"}), {"got 1 value"});  // no broadcast
  expectContainsAll(argsError({"--obstacle.center", "0.4,,0.7"}), {"value 2", "is not a number"});
}

TEST(OptionErrors, VectorElementOutOfRange) {
  expectContainsAll(argsError({"--control.K_V0", "1,2,3,-4,5,6,7"}),
                    {"--control.K_V0", "value 4 (-4) is out of range", ">= 0 (N*m*s/rad)"});
  expectContainsAll(argsError({"--trajectory.direction", "0,0,0"}), {"--trajectory.direction", "zero", "nonzero"});
}

TEST(OptionErrors, UnknownOption) {
  expectContainsAll(argsError({"--obstacle.stifness", "5"}), {"obstacle.stifness"});
  // No abbreviations: a unique prefix today may be ambiguous tomorrow.
  expectContainsAll(argsError({"--obstacle.stiff", "5"}), {"obstacle.stiff"});
  expectContainsAll(errorOf([] {
                      lwr::Scenario s;
                      lwr::setOption(s, "observer.K_X", "1");
                    }),
                    {"unknown option 'observer.K_X'"});
}

TEST(OptionErrors, BadChoiceOrBool) {
  expectContainsAll(argsError({"--integrator", "euler"}),
                    {"--integrator", "\"euler\" is not allowed", "rk-merson | rk3 | verlet | cpodes"});
  expectContainsAll(argsError({"--obstacle.enabled", "maybe"}), {"--obstacle.enabled", "not a bool", "true, false"});
  expectContainsAll(argsError({"--name", ""}), {"--name", "empty"});
  expectContainsAll(argsError({"--name", "a/b"}), {"name", "'/'"});
}

TEST(OptionErrors, RampFractionOutOfItsInterval) {
  expectContainsAll(argsError({"--trajectory.ramp_fraction", "0.7"}),
                    {"--trajectory.ramp_fraction: 0.7 is out of range; allowed: (0, 0.5]"});
  expectContainsAll(argsError({"--trajectory.ramp_fraction", "0"}), {"out of range"});
  EXPECT_EQ(argsError({"--trajectory.ramp_fraction", "0.5"}), "");  // closed end
  expectContainsAll(argsError({"--trajectory.cruise_fraction", "1"}), {"[0, 1)"});
}

TEST(OptionErrors, CrossFieldRules) {
  expectContainsAll(argsError({"--control.rate", "1000", "--integrator.max_step", "0.002"}),
                    {"integrator.max_step", "control.rate", "0.001"});
  EXPECT_EQ(argsError({"--control.rate", "500", "--integrator.max_step", "0.002"}), "");
  // r_relax must stay above the scaled detection thresholds (max 2 N*m x 2).
  expectContainsAll(argsError({"--monitor.r_relax", "3", "--monitor.r_low_scale", "2"}),
                    {"monitor.r_relax", "monitor.r_low_scale", "4"});
  EXPECT_EQ(argsError({"--monitor.r_relax", "3", "--monitor.r_low_scale", "1.4"}), "");
  expectContainsAll(argsError({"--monitor.r_low_scale", "0"}), {"monitor.r_low_scale", "> 0"});
  expectContainsAll(argsError({"--sensors.seed", "3e9"}), {"sensors.seed", "int"});
  EXPECT_EQ(argsError({"--sensors.seed", "2147483647"}), "");
  // CVODE cannot project the rotor constraints.
  expectContainsAll(argsError({"--integrator", "cvode", "--plant.rotor_model", "constrained"}),
                    {"integrator", "cvode", "plant.rotor_model", "implicit"});
  EXPECT_EQ(argsError({"--integrator", "cvode-adams"}), "");
  lwr::Scenario s;
  s.trajectory.rest_after = -1.0;  // set in code: still checked
  expectContainsAll(errorOf([&] { lwr::validateScenario(s); }), {"trajectory.rest_after", "-1", ">= 0"});
}

TEST(OptionErrors, RepeatedOnTheCommandLine) {
  expectContainsAll(argsError({"--control.Kp", "100", "--control.Kp", "200"}), {"control.Kp"});
}

TEST(OptionErrors, MalformedIniLine) {
  TempIni ini("[obstacle]\nstiffness = 2e4\nradius 0.05\n");
  expectContainsAll(errorOf([&] { lwr::loadScenarioFile(ini.path()); }),
                    {ini.path().c_str(), ":3:", "malformed line 'radius 0.05'"});
}

TEST(OptionErrors, IniUnknownKeyBadValueAndRepeatedKey) {
  TempIni unknown("name = x\n[obstacle]\nstifness = 2e4\n");
  expectContainsAll(errorOf([&] { lwr::loadScenarioFile(unknown.path()); }),
                    {unknown.path().c_str(), ":3:", "unknown option 'obstacle.stifness'"});
  TempIni bad("[obstacle]\nstiffness = -5\n");
  expectContainsAll(errorOf([&] { lwr::loadScenarioFile(bad.path()); }),
                    {":2: obstacle.stiffness: -5 is out of range; allowed: > 0 (N/m^n)"});
  TempIni twice("[control]\nKp = 1\nKd = 2\nKp = 3\n");
  expectContainsAll(errorOf([&] { lwr::loadScenarioFile(twice.path()); }), {":4:", "control.Kp", "line 2"});
}

TEST(OptionErrors, IniCrossFieldRuleNamesTheFile) {
  TempIni ini("[control]\nrate = 1000\n[integrator]\nmax_step = 0.01\n");
  expectContainsAll(errorOf([&] { lwr::loadScenarioFile(ini.path()); }), {ini.path().c_str(), "integrator.max_step"});
}

TEST(OptionErrors, MissingScenarioFile) {
  expectContainsAll(errorOf([] { lwr::loadScenarioFile("/nonexistent/scenario.ini"); }),
                    {"/nonexistent/scenario.ini", "cannot open"});
}
