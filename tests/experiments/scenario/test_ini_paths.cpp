// Paths in INI files (docs/options.md, "Syntax"): a relative model.file or
// model.controller_file in a --scenario or --config file resolves against
// that file's folder; on the command line it stays relative to the working
// directory; a bad one is named by the file and line that set it, before
// anything runs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <iterator>
#include <fstream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "experiments/scenario/options.h"
#include "model/lwr_parameters.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace lwr {
namespace {

// A folder dir/ with sub/arm.yaml (a copy of the shipped model), removed at the end.
class Folder {
 public:
  Folder() : dir_(fs::path(testing::TempDir()) / ("lwr_ini_paths_" + std::to_string(::getpid()) + "_" + next())) {
    fs::create_directories(dir_ / "sub");
    fs::copy_file(defaultModelFile(), dir_ / "sub" / "arm.yaml");
  }
  ~Folder() { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).lexically_normal().string(); }

 private:
  static std::string next() {
    static int n = 0;
    return std::to_string(++n);
  }
  fs::path dir_;
};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

TEST(IniPaths, ResolveAgainstTheFilesFolder) {
  EXPECT_EQ(resolveIniPath("sub/arm.yaml", "/data/study/s.ini"), "/data/study/sub/arm.yaml");
  EXPECT_EQ(resolveIniPath("../arm.yaml", "study/s.ini"), "arm.yaml");  // relative to the working directory, as the INI
  EXPECT_EQ(resolveIniPath("arm.yaml", "s.ini"), "arm.yaml");           // an INI in the working directory
  EXPECT_EQ(resolveIniPath("/abs/arm.yaml", "/data/s.ini"), "/abs/arm.yaml");
  EXPECT_EQ(resolveIniPath("", "/data/s.ini"), "");  // empty: the shipped model
  EXPECT_TRUE(isPathOption("model.file") && isPathOption("model.controller_file"));
  EXPECT_FALSE(isPathOption("name") || isPathOption("model.controller_dynamics"));
}

TEST(IniPaths, ScenarioAndConfigFilesResolveModelFiles) {
  const Folder dir;
  const Scenario s = loadScenarioFile(dir.write("s.ini", "[model]\nfile = sub/arm.yaml\n"));
  EXPECT_EQ(s.model.file, dir.path("sub/arm.yaml"));
  // --config: resolved too; the command line's own value wins and stays as typed.
  const std::string config = dir.write("c.ini", "[model]\ncontroller_file = sub/arm.yaml\nfile = sub/arm.yaml\n");
  const po::options_description desc = scenarioOptions();
  const std::string shipped = defaultModelFile();
  const char* argv[] = {"lwr-sim", "--model.file", shipped.c_str()};
  po::variables_map vm = parseCommandLine(3, argv, desc);
  storeConfigFile(config, desc, vm);
  Scenario c;
  applyOptions(vm, c);
  EXPECT_EQ(c.model.controller_file, dir.path("sub/arm.yaml"));
  EXPECT_EQ(c.model.file, shipped);
}

TEST(IniPaths, CommandLinePathsStayRelativeToTheWorkingDirectory) {
  const Folder dir;
  const char* argv[] = {"lwr-sim", "--model.file", "sub/arm.yaml"};
  const po::options_description desc = scenarioOptions();
  const po::variables_map vm = parseCommandLine(3, argv, desc);
  Scenario s;
  // The working directory has no sub/arm.yaml: the option, not a file, is named.
  EXPECT_EQ(errorOf([&] { applyOptions(vm, s); }), "--model.file: sub/arm.yaml: cannot open the model file");
}

TEST(IniPaths, BadModelFilesNameTheIniFileAndLine) {
  const Folder dir;
  const std::string ini = dir.write("s.ini", "name = x\n\n[model]\nfile = missing.yaml\n");
  EXPECT_EQ(errorOf([&] { loadScenarioFile(ini); }),
            ini + ":4: model.file: " + dir.path("missing.yaml") + ": cannot open the model file");
  const std::string config = dir.write("c.ini", "[model]\ncontroller_file = missing.yaml\n");
  const po::options_description desc = scenarioOptions();
  const char* argv[] = {"lwr-sim"};
  po::variables_map vm = parseCommandLine(1, argv, desc);
  storeConfigFile(config, desc, vm);
  Scenario s;
  EXPECT_EQ(errorOf([&] { applyOptions(vm, s); }),
            config + ":2: model.controller_file: " + dir.path("missing.yaml") + ": cannot open the model file");
  // A model file that loads but is refused names both the INI line and the model file's field.
  std::string text;
  {
    std::ifstream in(dir.path("sub/arm.yaml"));
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("d: 0.4, theta"), 13, "d: 0.45, theta");
  dir.write("sub/d3.yaml", text);
  const std::string d3 = dir.write("d3.ini", "[model]\nfile = sub/d3.yaml\n");
  const std::string msg = errorOf([&] { loadScenarioFile(d3); });
  EXPECT_EQ(msg.rfind(d3 + ":2: model.file: " + dir.path("sub/d3.yaml") +
                          ": collision_geometry.shapes[3] (link 3).p0_dh: link 3 capsule:", 0),
            0u)
      << msg;
}

}  // namespace
}  // namespace lwr
