// Grid expansion for lwr-batch (experiments/batch/grid.h): lists, ranges, linspace,
// vector lists, the product order, seeded samples, and errors naming the
// file and line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <clocale>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "experiments/batch/grid.h"
#include "experiments/scenario/options.h"
#include "model/lwr_parameters.h"

namespace lwr {
namespace {

std::string value(const GridCase& c, const std::string& option) {
  for (const auto& [k, v] : c.varied)
    if (k == option) return v;
  return "<none>";
}

// The OptionError message of parsing `text` as grid file "g.ini".
std::string errorOf(const std::string& text) {
  try {
    parseGridText(text, "g.ini").checkCases();
  } catch (const OptionError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Grid, FixedValuesOnlyIsOneCase) {
  const Grid g = parseGridText("strategy = stop\n[obstacle]\nstiffness = 2e4\n", "g.ini");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g.at(0).name, "case-0000");
  EXPECT_EQ(g.at(0).scenario.name, "case-0000");
  EXPECT_EQ(g.at(0).scenario.strategy.kind, "stop");
  EXPECT_EQ(g.at(0).scenario.obstacle.stiffness, 2e4);
  EXPECT_TRUE(g.at(0).varied.empty());
  EXPECT_TRUE(g.varied_options.empty());
}

TEST(Grid, ProductOrderFirstSlowestLastFastest) {
  const Grid g = parseGridText(
      "strategy = relax, stop\n"
      "[obstacle]\nstiffness = 1e4, 2e4, 5e4\n"
      "center = 0.38,-0.05,0.56; 0.40,-0.05,0.56\n",
      "g.ini");
  ASSERT_EQ(g.size(), 12u);
  ASSERT_EQ(g.varied_options, (std::vector<std::string>{"strategy", "obstacle.stiffness", "obstacle.center"}));
  for (std::size_t i = 0; i < 12; ++i) {
    const Scenario s = g.at(i).scenario;
    EXPECT_EQ(g.at(i).index, i);
    EXPECT_EQ(s.strategy.kind, i < 6 ? "relax" : "stop");
    EXPECT_EQ(s.obstacle.stiffness, (std::vector<double>{1e4, 2e4, 5e4})[(i / 2) % 3]);
    EXPECT_EQ(s.obstacle.center.x(), i % 2 ? 0.40 : 0.38);
    EXPECT_EQ(s.obstacle.center.y(), -0.05);
  }
  EXPECT_EQ(value(g.at(3), "obstacle.center"), "0.40,-0.05,0.56");
  // Strings and vectors are not /summary columns; doubles are.
  EXPECT_EQ(summaryParameters(g), (std::vector<std::string>{"obstacle.stiffness"}));
}

TEST(Grid, RangesInclusiveWithinHalfAStep) {
  const Grid g = parseGridText("[obstacle]\ndamping = 0:0.1:0.3\n", "g.ini");
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(value(g.at(3), "obstacle.damping"), "0.3");  // not 0.30000000000000004
  EXPECT_EQ(g.at(3).scenario.obstacle.damping, 0.3);
  EXPECT_EQ(parseGridText("[obstacle]\ndamping = 0:0.1:0.349\n", "g.ini").size(), 4u);
  EXPECT_EQ(parseGridText("[obstacle]\ndamping = 0:0.1:0.351\n", "g.ini").size(), 5u);
  EXPECT_EQ(parseGridText("[obstacle]\ndamping = 1:-0.5:0\n", "g.ini").size(), 3u);
}

TEST(Grid, Linspace) {
  const Grid g = parseGridText("[obstacle]\nstiffness = linspace(1e4, 2e4, 5)\n", "g.ini");
  ASSERT_EQ(g.size(), 5u);
  EXPECT_EQ(g.at(0).scenario.obstacle.stiffness, 1e4);
  EXPECT_EQ(g.at(1).scenario.obstacle.stiffness, 12500);
  EXPECT_EQ(g.at(4).scenario.obstacle.stiffness, 2e4);
  EXPECT_EQ(parseGridText("[obstacle]\nstiffness = linspace(1e4, 2e4, 1)\n", "g.ini").size(), 1u);
}

TEST(Grid, CaseNamesPaddedToTheCountWidth) {
  EXPECT_EQ(caseName(7, 12), "case-0007");
  EXPECT_EQ(caseName(7, 12345), "case-00007");
  EXPECT_EQ(caseName(99999, 100000), "case-099999");
}

TEST(Grid, SamplesAreSeededPerCase) {
  const std::string text =
      "[sample]\nn = 20\nseed = 1\nobstacle.stiffness = uniform(5e3, 2e4)\n"
      "obstacle.center = uniform(0.37,-0.06,0.55; 0.39,-0.04,0.57)\n";
  const Grid a = parseGridText(text, "g.ini");
  const Grid b = parseGridText(text, "g.ini");
  ASSERT_EQ(a.size(), 20u);
  std::set<double> seen;
  for (std::size_t i = 0; i < 20; ++i) {
    const Scenario s = a.at(i).scenario;
    EXPECT_EQ(s.obstacle.stiffness, b.at(i).scenario.obstacle.stiffness);
    EXPECT_EQ(s.obstacle.center, b.at(i).scenario.obstacle.center);
    EXPECT_GE(s.obstacle.stiffness, 5e3);
    EXPECT_LE(s.obstacle.stiffness, 2e4);
    EXPECT_GE(s.obstacle.center.y(), -0.06);
    EXPECT_LE(s.obstacle.center.y(), -0.04);
    seen.insert(s.obstacle.stiffness);
  }
  EXPECT_EQ(seen.size(), 20u);  // different for different i
  // Case i depends on (seed, i) only: the first cases of a longer sample are the same.
  std::string longer = text;
  longer.replace(longer.find("n = 20"), 6, "n = 30");
  EXPECT_EQ(parseGridText(longer, "g.ini").at(5).scenario.obstacle.stiffness,
            a.at(5).scenario.obstacle.stiffness);
  std::string other = text;
  other.replace(other.find("seed = 1"), 8, "seed = 2");
  EXPECT_NE(parseGridText(other, "g.ini").at(0).scenario.obstacle.stiffness,
            a.at(0).scenario.obstacle.stiffness);
}

TEST(Grid, SamplesAfterTheProductCells) {
  const Grid g = parseGridText("strategy = relax, stop\n[sample]\nn = 3\nobstacle.radius = uniform(0.03, 0.05)\n",
                               "g.ini");
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(g.at(2).scenario.strategy.kind, "relax");
  EXPECT_EQ(g.at(3).scenario.strategy.kind, "stop");
}

TEST(Grid, PaperTestAndStudies) {
  const Grid rotor = parseGridText(builtinStudyText("rotor"), "study rotor");
  ASSERT_EQ(rotor.size(), 12u);
  EXPECT_EQ(rotor.at(2).scenario.monitor.r_abort, 4.0);  // test 3
  EXPECT_EQ(rotor.at(1).scenario.monitor.r_relax, 3.0);  // test 2
  EXPECT_EQ(rotor.at(3).scenario.model.rotor_inertia_scale, 1.0);
  EXPECT_EQ(summaryParameters(rotor), (std::vector<std::string>{"model.rotor_inertia_scale", "paper_test"}));
  const Grid thresholds = parseGridText(builtinStudyText("thresholds"), "study thresholds");
  // 3 gains x (5 r_relax x 6 r_abort minus r_abort = 4 under r_relax = 4, 4.5)
  EXPECT_EQ(thresholds.size(), 84u);
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    const GridCase c = thresholds.at(i);
    if (c.scenario.monitor.r_abort != 0.0) {
      EXPECT_GT(c.scenario.monitor.r_abort, c.scenario.monitor.r_relax);
    }
  }
  const Grid noise = parseGridText(builtinStudyText("detection_noise"), "study detection_noise");
  ASSERT_EQ(noise.size(), 45u);
  EXPECT_EQ(noise.at(0).scenario.strategy.kind, "none");
  EXPECT_EQ(summaryParameters(noise), (std::vector<std::string>{"monitor.r_low_scale", "sensors.tau_noise"}));
  // The methods: 3 calibrations x 2 c x 2 spike filters x 3 lengths x 8 scales, the scale fastest.
  const Grid detection = parseGridText(builtinStudyText("detection"), "study detection");
  ASSERT_EQ(detection.size(), 288u);
  EXPECT_EQ(detection.at(0).scenario.monitor.calibration, "off");
  EXPECT_EQ(detection.at(0).scenario.model.controller_mass_scale, 1.1);
  EXPECT_EQ(detection.at(7).scenario.monitor.r_low_scale, 4.0);
  EXPECT_EQ(detection.at(8).scenario.monitor.spike_ticks, 3);
  EXPECT_EQ(detection.at(287).scenario.monitor.calibration, "dynamic");
  EXPECT_EQ(detection.at(287).scenario.monitor.spike_filter, "median");
  EXPECT_EQ(summaryParameters(detection), (std::vector<std::string>{"monitor.spike_ticks", "monitor.r_low_scale"}));
  const Grid integrators = parseGridText(builtinStudyText("integrators"), "study integrators");
  ASSERT_EQ(integrators.size(), 6u * 4u * 7u);
  EXPECT_EQ(integrators.at(0).scenario.integrator.kind, "rk-merson");
  EXPECT_EQ(integrators.at(integrators.size() - 1).scenario.integrator.kind, "cvode-adams");
  EXPECT_EQ(integrators.at(integrators.size() - 1).scenario.obstacle.stiffness, 1e7);
  EXPECT_EQ(integrators.at(6).scenario.integrator.accuracy, 1e-10);
  EXPECT_THROW(builtinStudyText("nope"), OptionError);
}

TEST(Grid, BadFilesNameFileLineAndRange) {
  EXPECT_NE(errorOf("\n[obstacle]\nstiffnes = 1\n").find("g.ini:3: unknown option 'obstacle.stiffnes'"),
            std::string::npos);
  const std::string bad_value = errorOf("[obstacle]\nstiffness = 1e4, -5\n");
  EXPECT_NE(bad_value.find("g.ini:2"), std::string::npos) << bad_value;
  EXPECT_NE(bad_value.find("allowed: > 0"), std::string::npos) << bad_value;
  EXPECT_NE(errorOf("[obstacle]\nradius = 0.1:0:0.3\n").find("g.ini:2"), std::string::npos);
  EXPECT_NE(errorOf("[obstacle]\nradius = 0.1:0.1\n").find("malformed range"), std::string::npos);
  EXPECT_NE(errorOf("[obstacle]\nradius = 0.3:0.1:0.1\n").find("empty"), std::string::npos);
  EXPECT_NE(errorOf("[obstacle]\nradius = linspace(0.1, 0.2, 0)\n").find("g.ini:2"), std::string::npos);
  EXPECT_NE(errorOf("[obstacle]\nradius =\n").find("g.ini:2"), std::string::npos);
  EXPECT_NE(errorOf("[obstacle]\nradius = 0.1,,0.2\n").find("empty value"), std::string::npos);
  EXPECT_NE(errorOf("[obstacle]\ncenter = 0.1,0.2\n").find("g.ini:2"), std::string::npos);
  EXPECT_NE(errorOf("garbage\n").find("g.ini:1"), std::string::npos);
  EXPECT_NE(errorOf("[sample]\nn = 0\n").find("g.ini:2"), std::string::npos);
  EXPECT_NE(errorOf("[sample]\nobstacle.radius = uniform(0.05, 0.03)\n").find("g.ini:2"), std::string::npos);
  // A case that breaks a rule between fields names the case and its values.
  const std::string bad_case = errorOf("strategy = relax\n[monitor]\nr_relax = 3, 5\nr_abort = 4\n");
  EXPECT_NE(bad_case.find("case-0001 (monitor.r_relax = 5)"), std::string::npos) << bad_case;
  EXPECT_NE(bad_case.find("monitor.r_abort"), std::string::npos) << bad_case;
  // ... unless such cases are skipped.
  EXPECT_EQ(parseGridText("[grid]\ninvalid = skip\n[monitor]\nr_relax = 3, 5\nr_abort = 4\n", "g.ini").size(), 1u);
}

// Relative model files in a grid file resolve against its folder (as in
// lwr-sim's INI files), and each listed file must load, named by its line.
TEST(Grid, ModelFilesRelativeToTheGridFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(testing::TempDir()) / ("lwr_grid_paths_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  fs::copy_file(defaultModelFile(), dir / "sub" / "arm.yaml", fs::copy_options::overwrite_existing);
  const std::string grid = (dir / "g.ini").string();
  std::ofstream(grid) << "model.file = sub/arm.yaml, " << defaultModelFile() << "\n";
  const Grid g = loadGridFile(grid);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g.at(0).scenario.model.file, (dir / "sub" / "arm.yaml").string());
  EXPECT_EQ(g.at(1).scenario.model.file, defaultModelFile());  // absolute: as given
  std::ofstream(grid) << "[obstacle]\nstiffness = 1e4\n[model]\nfile = sub/arm.yaml, sub/none.yaml\n";
  std::string message;
  try {
    loadGridFile(grid);
  } catch (const OptionError& e) {
    message = e.what();
  }
  EXPECT_EQ(message, grid + ":4: model.file: " + (dir / "sub" / "none.yaml").string() + ": cannot open the model file");
  fs::remove_all(dir);
}

// The start checks (experiments/sim/start_checks.h) run on every case before
// anything does, like validateScenario: the refused case is named with its
// values and the option, or dropped with invalid = skip.
TEST(Grid, StartChecksOfEveryCase) {
  // The default start pose, and the same with joint 7 at 3.2 rad, beyond its limits.
  const std::string grid = "[trajectory]\nq_initial = -0.6409,-1.4735,0.4965,0.1729,-0.4948,-1.5159,-0.5587; "
                           "-0.6409,-1.4735,0.4965,0.1729,-0.4948,-1.5159,3.2\n";
  const std::string bad = errorOf(grid);
  EXPECT_NE(bad.find("g.ini: case-0001 (trajectory.q_initial = "), std::string::npos) << bad;
  EXPECT_NE(bad.find("trajectory.q_initial: joint 7 at 3.2 rad"), std::string::npos) << bad;
  EXPECT_NE(bad.find("invalid = skip"), std::string::npos) << bad;
  const Grid kept = parseGridText("[grid]\ninvalid = skip\n" + grid, "g.ini");
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept.at(0).scenario.trajectory.q_initial[6], -0.5587);
}

// A grid may vary the strategy with fixed thresholds: the cases whose
// strategy ignores them are warned about when they run, not refused.
TEST(Grid, TheExampleGridOfStrategiesExpands) {
  const Grid g = loadGridFile(std::string(LWR_SOURCE_DIR) + "/experiments/examples/stiffness_strategies.ini");
  ASSERT_EQ(g.size(), 9u);
  EXPECT_EQ(g.at(0).scenario.strategy.kind, "none");
  EXPECT_EQ(g.at(0).scenario.monitor.r_relax, 3.0);
}

// Numbers of ranges, linspace(), uniform() and [sample] settings are decimal
// (parseNumber of experiments/scenario/ini.h), as option values are: no hex.
TEST(Grid, NumbersAreDecimalNeverHex) {
  EXPECT_NE(errorOf("[obstacle]\nradius = 0x0.1p0:0.01:0.05\n").find("g.ini:2: obstacle.radius: malformed range"),
            std::string::npos);
  EXPECT_NE(errorOf("[obstacle]\nradius = linspace(0.03, 0x1p-4, 3)\n").find("g.ini:2"), std::string::npos);
  EXPECT_NE(errorOf("[sample]\nobstacle.radius = uniform(0x1p-5, 0.05)\n").find("g.ini:2"), std::string::npos);
  EXPECT_NE(errorOf("[sample]\nn = 0x10\nobstacle.radius = uniform(0.03, 0.05)\n").find("g.ini:2"),
            std::string::npos);
  EXPECT_NE(errorOf("[sample]\nseed = 0x1\nobstacle.radius = uniform(0.03, 0.05)\n").find("g.ini:2"),
            std::string::npos);
  EXPECT_NE(errorOf("[obstacle]\nradius = 0.03:0.01:inf\n").find("malformed range"), std::string::npos);
  // A leading '+' stays allowed, as for option values.
  EXPECT_EQ(parseGridText("[obstacle]\nradius = +0.03:0.01:0.05\n", "g.ini").size(), 3u);
}

// A C locale with a decimal comma: an installed one, or one compiled with
// localedef into a temporary LOCPATH (glibc reads LOCPATH at setlocale).
bool setCommaLocale() {
  const char* const names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8"};
  auto comma = [&] {
    for (const char* name : names)
      if (std::setlocale(LC_ALL, name) && std::string(std::localeconv()->decimal_point) == ",") return true;
    return false;
  };
  if (comma()) return true;
  const std::string dir = testing::TempDir() + "lwr_grid_locales";
  const std::string make = "mkdir -p '" + dir + "' && localedef -i de_DE -f UTF-8 '" + dir +
                           "/de_DE.UTF-8' >/dev/null 2>&1";
  if (std::system(make.c_str()) != 0) return false;
  setenv("LOCPATH", dir.c_str(), 1);
  return comma();
}

// The text of generated values and the numbers read do not follow the C
// locale: a locale with a decimal comma changes nothing. (Skipped where no
// such locale exists and localedef cannot make one.)
TEST(Grid, ValuesDoNotDependOnTheLocale) {
  const std::string text = "[obstacle]\nradius = 0.03:0.005:0.04\n[sample]\nn = 2\nseed = 3\n"
                           "obstacle.stiffness = uniform(5e3, 2.5e4)\n";
  const Grid c_locale = parseGridText(text, "g.ini");
  if (!setCommaLocale()) {
    std::setlocale(LC_ALL, "C");
    GTEST_SKIP() << "no locale with a decimal comma installed";
  }
  const Grid other = parseGridText(text, "g.ini");
  std::setlocale(LC_ALL, "C");
  ASSERT_EQ(other.size(), c_locale.size());
  for (std::size_t i = 0; i < other.size(); ++i) {
    EXPECT_EQ(other.at(i).varied, c_locale.at(i).varied);
    EXPECT_EQ(other.at(i).scenario.obstacle.stiffness, c_locale.at(i).scenario.obstacle.stiffness);
  }
  EXPECT_EQ(value(other.at(2), "obstacle.radius"), "0.035");
}

// What lwr-batch writes as root attributes for the report.
TEST(Grid, RootListsNameVariedSampledAndParameterColumns) {
  const Grid g = parseGridText("paper_test = 1, 2\nstrategy = relax, stop\nintegrator = rk3\n[obstacle]\n"
                               "radius = 0.03, 0.04\n[sample]\nn = 2\nobstacle.stiffness = uniform(5e3, 2e4)\n",
                               "g.ini");
  using Lists = std::vector<std::pair<std::string, std::vector<std::string>>>;
  const Lists expected = {
      {"varied_options", {"paper_test", "strategy", "obstacle.radius"}},
      {"sampled_options", {"obstacle.stiffness"}},
      {"parameter_columns", {"paper_test", "obstacle.radius", "obstacle.stiffness"}},
      {"parameter_units", {"-", "m", "N/m^n"}},
      {"varied_roles", {"controller", "controller", "environment"}},
      {"sampled_roles", {"environment"}},
  };
  EXPECT_EQ(gridRootLists(g), expected);
  const Lists fixed = gridRootLists(parseGridText("strategy = stop\n", "g.ini"));
  ASSERT_EQ(fixed.size(), 6u);
  for (const auto& [name, values] : fixed) EXPECT_TRUE(values.empty()) << name;
}

// The built-in studies are the files of experiments/studies/, byte for byte.
TEST(Grid, StudiesAreTheShippedGridFiles) {
  for (const std::string& name : builtinStudies()) {
    std::ifstream in(std::string(LWR_SOURCE_DIR) + "/experiments/studies/" + name + ".ini", std::ios::binary);
    ASSERT_TRUE(in) << name;
    std::stringstream buf;
    buf << in.rdbuf();
    EXPECT_EQ(buf.str(), builtinStudyText(name)) << name;
  }
  EXPECT_EQ(builtinStudies(), (std::vector<std::string>{"thresholds", "rotor", "detection", "detection_noise", "integrators"}));
}

}  // namespace
}  // namespace lwr
