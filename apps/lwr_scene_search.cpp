// lwr-scene-search: places the obstacle of a scenario on a link's path
// (experiments/sim/scene_placement.h), generates seeded random feasible
// scenes (experiments/sim/scene_generator.h), or (--search) runs the
// scripted search for the paper's scene (apps/scene_search_trends.cpp).
// docs/simulation.md, "Scene", documents what it prints and writes.
#include <boost/program_options.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "apps/app_main.h"
#include "apps/scene_search_trends.h"
#include "experiments/scenario/options.h"
#include "experiments/scenario/robot_defaults.h"
#include "experiments/scenario/scenario_ini.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/scene_generator.h"
#include "experiments/sim/scene_placement.h"
#include "experiments/sim/simulator.h"
#include "experiments/sim/start_checks.h"
#include "model/urdf_robot.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kHelp =
    "lwr-scene-search: places the obstacle (obstacle 1, any shape) of a scenario on a link's path.\n"
    "\n"
    "  lwr-scene-search [--scenario FILE] --link N (--time T | --time-fraction F) [--distance S] [--lift H]\n"
    "                   [--radius R] [--out FILE.ini]\n"
    "      Runs the scenario without the obstacle (strategy none) and puts the sphere's centre where link N's\n"
    "      point S m along its axis from its proximal joint passes at time T (s, in the run) or at the fraction\n"
    "      F of the motion, moved ahead along that point's velocity by the sphere's plus the link's radius (so\n"
    "      the link meets it then) and H m up. Prints the centre; --out writes the scenario plus\n"
    "      obstacle.center (run it with lwr-sim --scenario FILE.ini). A sphere overlapping the arm at t = 0\n"
    "      is refused (exit 2). Defaults: --link 4, --distance 0.1, --lift 0, --radius the scenario's.\n"
    "  lwr-scene-search [--scenario FILE] --random N --out-dir DIR [--seed S] [--threads K]\n"
    "      N random feasible scenes on top of the scenario: start poses from IK of random flange start points,\n"
    "      tool down at a random yaw, inside the joint limits by 0.1 rad; the scenario's line; the sphere on\n"
    "      link 4's path at a random fraction 0.2-0.6 of the motion, 0.04-0.18 m from the elbow, 0-0.05 m up.\n"
    "      Kept when the start checks pass and the obstacle-free run stays within 95 % of every joint's range\n"
    "      and 1 cm of the line. Writes DIR/scene_IIII.ini, DIR/scenes.csv, DIR/rejections.csv and prints the\n"
    "      rejected attempts by reason. Scene i depends only on (S, i): the same at any --threads.\n"
    "  lwr-scene-search [--scenario FILE] --search [--poses | --quick]\n"
    "      The scripted search for the paper's scene: candidates on the forearm's path each run the paper's\n"
    "      three tests, ranked by feasibility (every joint within 95 % of its range) and the paper's trends.\n"
    "\n"
    "Every mode takes --robot NAME|FILE.urdf (model.robot on top of the scenario; docs/model.md, \"Robots from a\n"
    "URDF\"); the scene files it writes name the robot.\n"
    "Exit codes: 0 ok, 1 failed, 2 bad input (the message names the option). docs/simulation.md, \"Scene\".\n";

po::options_description cliOptions() {
  po::options_description d("lwr-scene-search");
  d.add_options()("help,h", "")("scenario", po::value<std::string>(), "")("link", po::value<int>(), "")(
      "time", po::value<double>(), "")("time-fraction", po::value<double>(), "")("distance", po::value<double>(), "")(
      "lift", po::value<double>(), "")("radius", po::value<double>(), "")("out", po::value<std::string>(), "")(
      "random", po::value<int>(), "")("seed", po::value<long long>(), "")("threads", po::value<int>(), "")(
      "out-dir", po::value<std::string>(), "")("search", "")("poses", "")("quick", "")(
      "robot", po::value<std::string>(), "");
  return d;
}

// Options of one mode only: any other given is an error naming it.
void allowOnly(const po::variables_map& vm, const std::string& mode, std::initializer_list<const char*> allowed) {
  for (const auto& [name, value] : vm) {
    bool ok = name == "scenario" || name == "robot";
    for (const char* a : allowed) ok = ok || name == a;
    if (!ok) throw lwr::OptionError("--" + name + ": not an option of " + mode + " (see --help)");
  }
}

std::string vecText(const lwr::Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6g,%.6g,%.6g", v.x(), v.y(), v.z());
  return buf;
}

int place(const po::variables_map& vm, lwr::Scenario sc) {
  allowOnly(vm, "the placement", {"link", "time", "time-fraction", "distance", "lift", "radius", "out"});
  if (vm.count("radius")) {
    char r[32];
    std::snprintf(r, sizeof r, "%.17g", vm["radius"].as<double>());
    lwr::setOption(sc, "obstacle.radius", r);
  }
  lwr::SceneTarget t;
  if (vm.count("link")) t.link = vm["link"].as<int>();
  if (vm.count("time")) t.time_s = vm["time"].as<double>();
  if (vm.count("time-fraction")) t.time_fraction = vm["time-fraction"].as<double>();
  if (vm.count("distance")) t.distance_m = vm["distance"].as<double>();
  if (vm.count("lift")) t.lift_m = vm["lift"].as<double>();
  const lwr::LwrParameters plant = lwr::loadScenarioModel(sc), controller = lwr::loadControllerModel(sc);
  lwr::targetTime(sc, t);  // bad target options before anything runs
  const lwr::Scenario free = lwr::obstacleFreeScenario(sc);
  lwr::checkStart(free, plant, controller);
  const lwr::RunResult run = lwr::simulateRun(free, plant, controller);
  const lwr::Placement p = lwr::placeObstacle(sc, plant, run, t);
  const lwr::Scenario placed = lwr::placedScenario(sc, p);
  lwr::checkStart(placed, plant, controller);
  std::printf("link %d at %.4f s, %.4g m from its proximal joint: point %s m, velocity %s m/s\n", t.link, p.time_s,
              t.distance_m, vecText(p.point).c_str(), vecText(p.velocity).c_str());
  std::printf("obstacle-free run: joints within %.3f of their half-ranges (|q - mid| / half-range)\n",
              lwr::maxJointRangeRatio(run, plant));
  std::printf("--obstacle.center %s\n", vecText(p.center).c_str());
  if (vm.count("out")) {
    const std::string path = vm["out"].as<std::string>();
    lwr::writeScenarioIni(placed, path, "lwr-scene-search: the sphere on link " + std::to_string(t.link) + " at " +
                                            std::to_string(p.time_s) + " s");
    std::printf("wrote %s\n", path.c_str());
  }
  return lwr::app::kOk;
}

void writeTables(const lwr::SceneSet& set, const std::string& dir) {
  std::ofstream scenes(dir + "/scenes.csv");
  scenes.precision(17);  // the values read back exactly
  scenes << "index,ok,attempts,file,q_initial_1,q_initial_2,q_initial_3,q_initial_4,q_initial_5,q_initial_6,"
            "q_initial_7,center_x,center_y,center_z,link,time_s,distance_m,lift_m,range_ratio\n";
  for (const lwr::GeneratedScene& g : set.scenes) {
    char name[32];
    std::snprintf(name, sizeof name, "scene_%04zu.ini", g.index);
    scenes << g.index << "," << g.ok << "," << g.attempts << "," << (g.ok ? name : "");
    for (int j = 0; j < lwr::kNumJoints; ++j) scenes << "," << g.scenario.trajectory.q_initial[j];
    for (int i = 0; i < 3; ++i) scenes << "," << g.placement.center[i];
    scenes << "," << g.target.link << "," << g.placement.time_s << "," << g.target.distance_m << "," << g.target.lift_m
           << "," << g.range_ratio << "\n";
    if (g.ok) lwr::writeScenarioIni(g.scenario, dir + "/" + name, "lwr-scene-search --random: scene " +
                                                                       std::to_string(g.index));
  }
  std::ofstream rej(dir + "/rejections.csv");
  rej << "reason,attempts\naccepted," << set.accepted << "\n";
  for (int r = 0; r < lwr::kNumSceneRejections; ++r)
    rej << lwr::sceneRejectionName(static_cast<lwr::SceneRejection>(r)) << "," << set.rejected[r] << "\n";
  if (!scenes || !rej) throw std::runtime_error(dir + ": cannot write the tables");
}

int randomScenes(const po::variables_map& vm, const lwr::Scenario& sc) {
  allowOnly(vm, "--random", {"random", "seed", "threads", "out-dir"});
  const int n = vm["random"].as<int>();
  if (n < 1 || n > 100000) throw lwr::OptionError("--random: " + std::to_string(n) + " is out of range; allowed: 1..100000");
  if (!vm.count("out-dir")) throw lwr::OptionError("--out-dir: required with --random");
  lwr::SceneGeneratorConfig cfg;
  if (vm.count("seed")) {
    const long long s = vm["seed"].as<long long>();
    if (s < 0 || s > 4294967295LL)
      throw lwr::OptionError("--seed: " + std::to_string(s) + " is out of range; allowed: 0..4294967295");
    cfg.seed = static_cast<std::uint32_t>(s);
  }
  const int threads = vm.count("threads") ? vm["threads"].as<int>()
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 1) throw lwr::OptionError("--threads: " + std::to_string(threads) + " is out of range; allowed: >= 1");
  const std::string dir = vm["out-dir"].as<std::string>();
  std::filesystem::create_directories(dir);
  const lwr::SceneSet set = lwr::generateScenes(sc, cfg, 0, static_cast<std::size_t>(n), threads);
  writeTables(set, dir);
  std::printf("%-16s %8s %7s\n", "attempts", "count", "share");
  std::printf("%-16s %8ld %6.1f%%\n", "accepted", set.accepted, 100.0 * set.accepted / set.attempts);
  for (int r = 0; r < lwr::kNumSceneRejections; ++r)
    std::printf("%-16s %8ld %6.1f%%\n", lwr::sceneRejectionName(static_cast<lwr::SceneRejection>(r)), set.rejected[r],
                100.0 * set.rejected[r] / set.attempts);
  std::printf("%-16s %8ld\nwrote %ld scenes to %s\n", "total", set.attempts, set.accepted, dir.c_str());
  return set.accepted == n ? lwr::app::kOk : lwr::app::kRunFailed;
}

int run(int argc, char** argv) {
  const po::options_description desc = cliOptions();
  const po::variables_map vm = lwr::parseCommandLine(argc, argv, desc);
  if (vm.count("help")) {
    std::fputs(kHelp, stdout);
    return lwr::app::kOk;
  }
  std::string robot;
  if (vm.count("robot")) {
    robot = vm["robot"].as<std::string>();
    if (lwr::isPathValue("model.robot", robot)) robot = std::filesystem::absolute(robot).lexically_normal().string();
    try {
      lwr::loadRobot(robot);
      lwr::loadRobotDefaults(robot);
    } catch (const lwr::InputError& e) {
      throw lwr::OptionError(std::string("--robot: ") + e.what());
    }
  }
  // The robot's defaults under the scenario file (experiments/scenario/robot_defaults.h).
  lwr::Scenario sc = vm.count("scenario") ? lwr::loadScenarioFile(vm["scenario"].as<std::string>(), robot)
                                          : lwr::robotScenario(robot);
  if (!robot.empty()) {
    sc.model.robot = robot;
    lwr::validateScenario(sc);
  }
  if (vm.count("search")) {
    allowOnly(vm, "--search", {"search", "poses", "quick"});
    if (vm.count("poses") && vm.count("quick")) throw lwr::OptionError("--poses, --quick: give at most one");
    return lwr::app::runTrendSearch(sc, vm.count("quick") > 0, vm.count("poses") > 0);
  }
  if (vm.count("random")) return randomScenes(vm, sc);
  if (vm.count("poses") || vm.count("quick"))
    throw lwr::OptionError("--" + std::string(vm.count("poses") ? "poses" : "quick") + ": an option of --search");
  return place(vm, sc);
}

}  // namespace

int main(int argc, char** argv) { return lwr::app::guarded("lwr-scene-search", run, argc, argv); }
