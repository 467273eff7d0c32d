#pragma once
// A robot's own defaults (docs/options.md, "A robot's defaults"; docs/design.md
// sec. 8): the scene, thresholds and gains that suit the robot named by
// model.robot, in an INI file of options next to its side file (NAME.yaml ->
// NAME.ini; model/robots/NAME/NAME.ini for the shipped ones). Precedence:
// the built-in defaults < the robot's file < --scenario file < --config file
// < the command line (a grid's values and samples in lwr-batch).
//
// The file holds table options (`[section]` prefixes as in any scenario file)
// except `name` and `model.*`, and one section of its own, `[paper_tests]`,
// with `r_relax` and `r_abort` (N*m): the thresholds of the paper's tests 2
// (r_relax) and 3 (both) on this robot, which paperTests() uses instead of
// the LWR's 3 and 4 N*m. A robot without the file runs on the built-in
// defaults (the LWR's scene).
#include <string>
#include <vector>

#include "experiments/scenario/ini.h"
#include "experiments/scenario/scenario.h"

namespace lwr {

struct RobotDefaults {
  std::string path;    // "" when the robot has no defaults file
  std::string text;    // exactly as read
  std::string sha256;  // of text
  std::vector<IniEntry> options;  // the table options, in file order
  double paper_r_relax = 3.0, paper_r_abort = 4.0;  // N*m, [paper_tests]
};

// The defaults file of model.robot `robot` (NAME or FILE.urdf): its side
// file's path with the extension .ini; "" for an empty robot.
std::string robotDefaultsFile(const std::string& robot);

// Reads and checks that file (OptionError naming FILE:LINE and the key), once
// per path and process; an absent file gives an empty RobotDefaults.
const RobotDefaults& loadRobotDefaults(const std::string& robot);

// The robot's defaults applied to s (which keeps every option the file does
// not name): s.robot_defaults, s.paper_r_relax and s.paper_r_abort set.
// Nothing for an empty s.model.robot.
void applyRobotDefaults(Scenario& s);

// The built-in defaults with model.robot = robot and its defaults applied
// (Scenario{} for an empty robot: the LWR's paper scene, bit for bit).
Scenario robotScenario(const std::string& robot);

}  // namespace lwr
