// lwr-batch --study claims (experiments/batch/claims_study.h).
#include "experiments/batch/claims_study.h"

#include <chrono>
#include <cmath>
#include <random>

#include "experiments/batch/grid_values.h"
#include "experiments/scenario/ini.h"
#include "experiments/scenario/options.h"
#include "experiments/scenario/robot_defaults.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/scene_generator.h"

namespace lwr {
namespace {

std::string vectorText(const std::vector<double>& v) {
  std::string t;
  for (std::size_t i = 0; i < v.size(); ++i) t += (i ? "," : "") + grid::exactText(v[i]);
  return t;
}

// A [claims] number: finite, and an integer in [min, max] when `integer`.
double settingNumber(const IniEntry& e, const std::string& source, double min, double max, bool integer) {
  double v = 0.0;
  if (!grid::parseFinite(e.value, v) || v < min || v > max || (integer && v != std::trunc(v)))
    throw OptionError(source + ":" + std::to_string(e.line) + ": [claims] " + e.name + " = '" + e.value +
                      "'; allowed: " + (integer ? "an integer" : "a number") + " in [" + grid::exactText(min) +
                      ", " + grid::exactText(max) + "]");
  return v;
}

// The base scenario: the default one (the robot's, with model.robot:
// experiments/scenario/robot_defaults.h) with the options of the text's other sections.
Scenario baseScenario(const std::string& text, const std::string& source) {
  const std::vector<IniEntry> entries = parseIni(text, source);
  std::string robot;
  for (const IniEntry& e : entries)
    if (e.key == "model.robot") robot = e.value;
  Scenario base;
  try {
    base = robotScenario(robot);
  } catch (const OptionError& e) {
    throw OptionError(source + ": model.robot: " + e.what());
  }
  for (const IniEntry& e : entries) {
    if (e.section == "claims") continue;
    if (!findOption(e.key) || e.key == "name")
      throw OptionError(source + ":" + std::to_string(e.line) + ": unknown option '" + e.key +
                        "'; allowed: [claims] scenes, seed, stiffness_min, stiffness_max and the options of "
                        "docs/options.md except name");
    setOption(base, e.key, e.value);
  }
  validateScenario(base);
  return base;
}

// Test t (1..3) of one generated scene with its stiffness: case `index` of `total`.
GridCase sceneCase(const GeneratedScene& g, double stiffness, int t, std::size_t index, std::size_t total) {
  Scenario s = g.scenario;
  s.obstacle.stiffness = stiffness;
  GridCase c;
  c.index = index;
  c.name = caseName(index, total);
  c.scenario = paperTests(s)[static_cast<std::size_t>(t - 1)];
  c.scenario.name = c.name;
  validateScenario(c.scenario);
  const Vec7& q = s.trajectory.q_initial;
  const Vec3& center = s.obstacle.center;
  c.varied = {{"scene", std::to_string(g.index)},
              {"paper_test", std::to_string(t)},
              {"obstacle.stiffness", grid::exactText(stiffness)},
              {"trajectory.q_initial", vectorText(std::vector<double>(q.data(), q.data() + q.size()))},
              {"obstacle.center", vectorText({center.x(), center.y(), center.z()})}};
  c.extra_parameters = {{"scene", static_cast<double>(g.index)}, {"paper_test", static_cast<double>(t)}};
  return c;
}

}  // namespace

std::string claimsStudyText(bool quick) {
  return "# lwr-batch --study claims" + std::string(quick ? " --quick" : "") +
         ": the paper's three tests (paper_test 1, 2, 3 = lwr-sim --test 1/2/3)\n"
         "# on seeded random feasible scenes (lwr-scene-search --random with this seed: scene i is its\n"
         "# scene_i.ini), the obstacle stiffness of each scene log-uniform in [stiffness_min, stiffness_max].\n"
         "# Per scene: test 2 / test 1 ratios, test 3's abort; summaries in /study/claims (docs/schema.md).\n"
         "[claims]\nscenes = " +
         std::to_string(quick ? kClaimsQuickScenes : kClaimsScenes) +
         "\nseed = 1\nstiffness_min = 1e3   # N/m\nstiffness_max = 1e5   # N/m\n";
}

ClaimsSettings claimsSettings(const std::string& text, const std::string& source) {
  ClaimsSettings s;
  int line_min = 0;
  for (const IniEntry& e : parseIni(text, source)) {
    if (e.section != "claims") continue;
    if (e.name == "scenes") s.scenes = static_cast<std::size_t>(settingNumber(e, source, 1, 100000, true));
    else if (e.name == "seed") s.seed = static_cast<std::uint32_t>(settingNumber(e, source, 0, 4294967295.0, true));
    else if (e.name == "stiffness_min") {
      s.stiffness_min = settingNumber(e, source, 1e-3, 1e12, false);
      line_min = e.line;
    } else if (e.name == "stiffness_max") s.stiffness_max = settingNumber(e, source, 1e-3, 1e12, false);
    else
      throw OptionError(source + ":" + std::to_string(e.line) + ": unknown [claims] setting '" + e.name +
                        "'; allowed: scenes, seed, stiffness_min, stiffness_max");
  }
  if (s.stiffness_max < s.stiffness_min)
    throw OptionError(source + ":" + std::to_string(line_min) + ": [claims] stiffness_min = " +
                      grid::exactText(s.stiffness_min) + " is above stiffness_max = " +
                      grid::exactText(s.stiffness_max) + "; allowed: stiffness_min <= stiffness_max");
  return s;
}

double claimsStiffness(std::uint32_t seed, std::size_t scene, double lo, double hi) {
  std::seed_seq seq{seed, static_cast<std::uint32_t>(scene), 1u};
  std::mt19937_64 gen(seq);
  const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;  // as the grids' draws (docs/batch.md)
  const double a = std::log10(lo), b = std::log10(hi);
  return std::pow(10.0, a + u * (b - a));
}

ClaimsStudy buildClaimsStudy(const std::string& text, const std::string& source, unsigned threads) {
  const ClaimsSettings settings = claimsSettings(text, source);
  const Scenario base = baseScenario(text, source);
  SceneGeneratorConfig cfg;
  cfg.seed = settings.seed;
  const auto t0 = std::chrono::steady_clock::now();
  const SceneSet set = generateScenes(base, cfg, 0, settings.scenes, static_cast<int>(std::max(1u, threads)));
  ClaimsStudy study;
  ClaimsGeneration& gen = study.generation;
  gen.generation_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  gen.seed = settings.seed;
  gen.scenes_requested = settings.scenes;
  gen.scenes_generated = static_cast<std::size_t>(set.accepted);
  gen.attempts = set.attempts;
  for (int r = 0; r < kNumSceneRejections; ++r)
    gen.rejected.emplace_back(sceneRejectionName(static_cast<SceneRejection>(r)), set.rejected[r]);
  gen.stiffness_min_N_per_m = settings.stiffness_min;
  gen.stiffness_max_N_per_m = settings.stiffness_max;
  std::vector<GridCase> cases;
  const std::size_t total = 3 * gen.scenes_generated;
  for (const GeneratedScene& g : set.scenes) {
    if (!g.ok) continue;
    const double k = claimsStiffness(settings.seed, g.index, settings.stiffness_min, settings.stiffness_max);
    for (int t = 1; t <= 3; ++t) cases.push_back(sceneCase(g, k, t, cases.size(), total));
  }
  if (cases.empty()) throw OptionError(source + ": no feasible scene was generated; nothing to run");
  study.grid = Grid::fromCases(source, text,
                               {"scene", "paper_test", "obstacle.stiffness", "trajectory.q_initial", "obstacle.center"},
                               std::move(cases));
  return study;
}

namespace {

std::string percent(double share) {
  if (std::isnan(share)) return "-";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100.0 * share);
  return buf;
}

std::string quartileText(const Quartiles& q) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g [%.3g, %.3g]", q.median, q.q1, q.q3);
  return buf;
}

}  // namespace

void printClaims(std::FILE* out, const ClaimsAnalysis& a, const ClaimsGeneration& gen) {
  std::size_t ok = 0, compared = 0;
  for (const ClaimsScene& s : a.scenes) {
    ok += s.ok;
    compared += s.compared;
  }
  std::fprintf(out, "\nclaims study (seed %u): %zu scenes requested, %zu generated in %ld attempts (%.1f s); rejected:",
               gen.seed, gen.scenes_requested, gen.scenes_generated, gen.attempts, gen.generation_wall_s);
  for (const auto& [reason, count] : gen.rejected) std::fprintf(out, " %s %ld", reason.c_str(), count);
  std::fprintf(out, "\n%zu scenes run, %zu with all three tests ok, %zu compared (test 1 and 2 ratios finite)\n",
               a.scenes.size(), ok, compared);
  std::fprintf(out, "\nrelaxing the orientation (test 2 against test 1), share of the compared scenes:\n");
  std::fprintf(out, "%-24s %6s %10s %14s %8s %11s  %-22s %-22s %s\n", "group", "scenes", "cuts force",
               "cuts pos. err.", "both", "ori. recov.", "force ratio", "position-error ratio",
               "orientation-error ratio");
  for (const ClaimsGroup& g : a.groups)
    std::fprintf(out, "%-24s %6zu %10s %14s %8s %11s  %-22s %-22s %s\n", g.name.c_str(), g.scenes,
                 percent(g.share_cuts_force).c_str(), percent(g.share_cuts_position_error).c_str(),
                 percent(g.share_cuts_both).c_str(), percent(g.share_orientation_recovered).c_str(),
                 quartileText(g.force_ratio).c_str(), quartileText(g.position_error_ratio).c_str(),
                 quartileText(g.orientation_error_ratio).c_str());
  const ClaimsGroup& all = a.groups.front();
  std::fprintf(out,
               "(ratios: median [first quartile, third quartile]; recovered: test 2 relaxed and ends within 1 deg)\n"
               "test 3: aborted in %s of the compared scenes, at rest %s s after the abort (median [q1, q3])\n",
               percent(all.share_aborted).c_str(), quartileText(all.rest_after_abort_s).c_str());
}

ClaimsAnalysis finishClaimsStudy(const std::string& output, const ClaimsGeneration& gen) {
  const ClaimsAnalysis a = analyzeClaims(readSummary(output));
  writeClaimsStudy(output, a, gen);
  return a;
}

}  // namespace lwr
