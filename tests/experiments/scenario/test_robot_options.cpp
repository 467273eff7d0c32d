// model.robot (docs/options.md): the `--robot` short form, one way to name the
// robot (model.robot and model.file exclude each other), a URDF robot's one
// dynamics set, the thresholds' default of 1 % of the robot's effort limits,
// and a FILE.urdf in an INI file resolved against the file's folder; a
// robot's own defaults (NAME.ini, experiments/scenario/robot_defaults.h):
// none without a robot, inside the robot's limits, under a scenario file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "experiments/scenario/options.h"
#include "experiments/scenario/robot_defaults.h"
#include "model/urdf_robot.h"

namespace po = boost::program_options;

namespace lwr {
namespace {

Scenario fromArgs(std::vector<std::string> args) {
  args.insert(args.begin(), "lwr-sim");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  const po::options_description desc = scenarioOptions();
  const po::variables_map vm = parseCommandLine(static_cast<int>(argv.size()), argv.data(), desc);
  Scenario s;
  applyOptions(vm, s);
  return s;
}

std::string argsError(const std::vector<std::string>& args) {
  try {
    fromArgs(args);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST(RobotOptions, ShortFormAndThresholdDefault) {
  const Scenario a = fromArgs({"--robot", "lwr4"}), b = fromArgs({"--model.robot=lwr4"}), c = fromArgs({"--robot=lwr4"});
  EXPECT_EQ(a.model.robot, "lwr4");
  EXPECT_EQ(b.model.robot, "lwr4");
  EXPECT_EQ(c.model.robot, "lwr4");
  // 1 % of the URDF's efforts: the LWR4's are the paper's, so today's default exactly.
  const Vec7 expected = loadRobot("lwr4").tau_max_Nm / 100.0;
  EXPECT_EQ(a.monitor.r_low, expected);
  EXPECT_EQ(a.monitor.r_low, Scenario{}.monitor.r_low);
  // Given, it stays as given.
  EXPECT_EQ(fromArgs({"--robot", "lwr4", "--monitor.r_low", "3"}).monitor.r_low, Vec7::Constant(3.0));
}

TEST(RobotOptions, ThresholdsFollowTheRobotsEfforts) {
  // A copy of lwr4 with other efforts: r_low becomes 1 % of them.
  const std::string dir = ::testing::TempDir() + "robot_options_arm";
  std::filesystem::create_directories(dir);
  const std::string src = robotsDirectory() + "/lwr4/";
  std::ifstream u(src + "lwr4.urdf"), y(src + "lwr4.yaml");
  std::string urdf((std::istreambuf_iterator<char>(u)), {}), side((std::istreambuf_iterator<char>(y)), {});
  for (std::size_t at; (at = urdf.find("effort=\"200.0\"")) != std::string::npos;) urdf.replace(at, 14, "effort=\"87.0\"");
  side.replace(side.find("urdf: lwr4.urdf"), 15, "urdf: arm.urdf");
  std::ofstream(dir + "/arm.urdf") << urdf;
  std::ofstream(dir + "/arm.yaml") << side;
  std::ofstream(dir + "/sources.md") << "test\n";
  const Scenario s = fromArgs({"--robot", dir + "/arm.urdf"});
  EXPECT_EQ(s.monitor.r_low[0], 0.87);
  EXPECT_EQ(s.monitor.r_low[2], 1.0);
  EXPECT_EQ(s.monitor.r_low[6], 0.4);
  // In an INI file, FILE.urdf is relative to that file; a NAME is not a path.
  std::ofstream(dir + "/s.ini") << "[model]\nrobot = arm.urdf\n";
  EXPECT_EQ(loadScenarioFile(dir + "/s.ini").model.robot, dir + "/arm.urdf");
  std::ofstream(dir + "/n.ini") << "[model]\nrobot = lwr4\n";
  EXPECT_EQ(loadScenarioFile(dir + "/n.ini").model.robot, "lwr4");
}

TEST(RobotOptions, OneWayToNameTheRobot) {
  EXPECT_CONTAINS(argsError({"--robot", "lwr4", "--model.file", defaultModelFile()}),
                  "model.robot: 'lwr4' and model.file '" + defaultModelFile() + "' both name the robot");
  EXPECT_CONTAINS(argsError({"--robot", "lwr4", "--model.controller_dynamics", "gaz2016_verbatim"}),
                  "model.controller_dynamics: gaz2016_verbatim with model.robot 'lwr4'; allowed: recommended");
  EXPECT_EQ(argsError({"--robot", "lwr4", "--model.controller_file", defaultModelFile(), "--model.controller_dynamics",
                       "gaz2016_verbatim"}),
            "");
  EXPECT_CONTAINS(argsError({"--robot", "nosuch"}), "--model.robot: model.robot: no robot 'nosuch' in");
}

TEST(RobotDefaults, NoneWithoutARobot) {
  // The default run's scenario is the table's defaults, option for option.
  EXPECT_EQ(scenarioAttributes(robotScenario("")), scenarioAttributes(Scenario{}));
  EXPECT_EQ(robotScenario("").robot_defaults, "");
  EXPECT_EQ(robotDefaultsFile("panda"), robotsDirectory() + "/panda/panda.ini");
}

TEST(RobotDefaults, EachShippedStartIsInsideItsLimits) {
  for (const char* name : {"panda", "iiwa14"}) {
    Scenario s = robotScenario(name);
    validateScenario(s);  // as every program does before a run (the r_low rule)
    const LwrParameters p = loadRobot(name);
    EXPECT_EQ(s.model.robot, name);
    EXPECT_EQ(s.robot_defaults, robotDefaultsFile(name));
    for (int j = 0; j < 7; ++j) {
      EXPECT_GE(s.trajectory.q_initial[j], p.q_min_rad[j] + 0.1) << name << " joint " << j + 1;
      EXPECT_LE(s.trajectory.q_initial[j], p.q_max_rad[j] - 0.1) << name << " joint " << j + 1;
    }
    // Not set by the file: 1 % of the efforts. The paper's tests' thresholds (paperTests;
    // tests/apps/test_robot_defaults.py) lie above every r_low (r_relax) and above r_relax (r_abort).
    EXPECT_EQ(s.monitor.r_low, p.tau_max_Nm / 100.0) << name;
    EXPECT_GT(s.paper_r_relax, s.monitor.r_low.maxCoeff()) << name;
    EXPECT_GT(s.paper_r_abort, s.paper_r_relax) << name;
    EXPECT_EQ(s.monitor.r_relax, 0.0) << name << ": a custom scenario keeps the table's r_relax";
  }
}

TEST(RobotDefaults, UnderTheScenarioFile) {
  const std::string dir = ::testing::TempDir() + "robot_defaults";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/s.ini") << "[model]\nrobot = panda\n[obstacle]\nstiffness = 2e4\n";
  const Scenario s = loadScenarioFile(dir + "/s.ini"), robot = robotScenario("panda");
  EXPECT_EQ(s.obstacle.stiffness, 2e4);
  EXPECT_EQ(s.obstacle.center, robot.obstacle.center);
  EXPECT_EQ(s.trajectory.q_initial, robot.trajectory.q_initial);
  EXPECT_NE(s.trajectory.q_initial, Scenario{}.trajectory.q_initial);
  // The caller's robot (its command line) over the file's.
  EXPECT_EQ(loadScenarioFile(dir + "/s.ini", "iiwa14").trajectory.q_initial,
            robotScenario("iiwa14").trajectory.q_initial);
}

}  // namespace
}  // namespace lwr
