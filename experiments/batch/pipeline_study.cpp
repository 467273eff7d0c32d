// lwr-batch --study pipeline (experiments/batch/pipeline_study.h).
#include "experiments/batch/pipeline_study.h"

#include <cmath>
#include <random>
#include <sstream>

#include "experiments/batch/grid_values.h"
#include "experiments/scenario/ini.h"
#include "experiments/scenario/options.h"
#include "experiments/sim/runner.h"
#include "experiments/sim/scene_placement.h"
#include "experiments/sim/simulator.h"
#include "experiments/sim/start_checks.h"

namespace lwr {
namespace {

OptionError settingError(const IniEntry& e, const std::string& source, const std::string& allowed) {
  return OptionError(source + ":" + std::to_string(e.line) + ": [pipeline] " + e.name + " = '" + e.value +
                     "'; allowed: " + allowed);
}

std::vector<double> numberList(const IniEntry& e, const std::string& source) {
  std::vector<double> out;
  std::stringstream in(e.value);
  for (std::string item; std::getline(in, item, ',');) {
    double v = 0.0;
    if (!grid::parseFinite(item, v) || v < 0.0) throw settingError(e, source, "a comma-separated list of numbers >= 0");
    out.push_back(v);
  }
  if (out.empty() || out.size() > 10) throw settingError(e, source, "1 to 10 numbers >= 0");
  return out;
}

double integerSetting(const IniEntry& e, const std::string& source, double max) {
  double v = 0.0;
  if (!grid::parseFinite(e.value, v) || v < 0.0 || v > max || v != std::trunc(v))
    throw settingError(e, source, "an integer in [0, " + grid::exactText(max) + "]");
  return v;
}

Scenario baseScenario(const std::string& text, const std::string& source) {
  Scenario base;
  for (const IniEntry& e : parseIni(text, source)) {
    if (e.section == "pipeline") continue;
    if (!findOption(e.key) || e.key == "name")
      throw OptionError(source + ":" + std::to_string(e.line) + ": unknown option '" + e.key +
                        "'; allowed: [pipeline] contacts, seed, tau_noise, q_noise and the options of "
                        "docs/options.md except name");
    setOption(base, e.key, e.value);
  }
  validateScenario(base);
  return base;
}

double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// The placed scenario of contact `contact` on link `link` (1..7), or false after kPipelineAttempts draws.
bool placeContact(const Scenario& base, const LwrParameters& plant, const LwrParameters& controller,
                  const RunResult& free_run, std::uint32_t seed, int link, std::size_t contact, Scenario& out) {
  const CollisionCapsule& cap = plant.capsules[static_cast<std::size_t>(link - 1)];
  const double length = (cap.p1_m - cap.p0_m).norm();
  for (int attempt = 0; attempt < kPipelineAttempts; ++attempt) {
    std::seed_seq seq{seed, static_cast<std::uint32_t>(link), static_cast<std::uint32_t>(contact),
                      static_cast<std::uint32_t>(attempt)};
    std::mt19937_64 g(seq);
    SceneTarget t;
    t.link = link;
    t.time_fraction = 0.15 + 0.7 * uniform(g);
    t.distance_m = uniform(g) * length;
    try {
      out = placedScenario(base, placeObstacle(base, plant, free_run, t));
      checkStart(out, plant, controller);
      return true;
    } catch (const InputError&) {
    }
  }
  return false;
}

}  // namespace

std::string pipelineStudyText(bool quick) {
  return "# lwr-batch --study pipeline" + std::string(quick ? " --quick" : "") +
         ": the collision pipeline scored against the truth (docs/pipeline.md)\n"
         "# over random contacts on every link (the sphere placed on the link's path at a random time and\n"
         "# point), each at every sensor noise level (tau_noise, q_noise: the i-th values form level i).\n"
         "# Confusion matrix and scores in /study/pipeline (docs/schema.md).\n"
         "[pipeline]\ncontacts = " +
         std::to_string(quick ? kPipelineQuickContacts : kPipelineContacts) +
         "\nseed = 1\ntau_noise = 0, 0.05, 0.2   # N*m\nq_noise = 0, 1e-5, 1e-4     # rad\n";
}

PipelineSettings pipelineSettings(const std::string& text, const std::string& source) {
  PipelineSettings s;
  int tau_line = 0;
  for (const IniEntry& e : parseIni(text, source)) {
    if (e.section != "pipeline") continue;
    if (e.name == "contacts") {
      s.contacts = static_cast<std::size_t>(integerSetting(e, source, 1000));
      if (s.contacts == 0) throw settingError(e, source, "an integer in [1, 1000]");
    } else if (e.name == "seed") s.seed = static_cast<std::uint32_t>(integerSetting(e, source, 4294967295.0));
    else if (e.name == "tau_noise") {
      s.tau_noise = numberList(e, source);
      tau_line = e.line;
    } else if (e.name == "q_noise") s.q_noise = numberList(e, source);
    else
      throw OptionError(source + ":" + std::to_string(e.line) + ": unknown [pipeline] setting '" + e.name +
                        "'; allowed: contacts, seed, tau_noise, q_noise");
  }
  if (s.tau_noise.size() != s.q_noise.size())
    throw OptionError(source + ":" + std::to_string(tau_line) + ": [pipeline] tau_noise has " +
                      std::to_string(s.tau_noise.size()) + " values and q_noise " + std::to_string(s.q_noise.size()) +
                      "; allowed: as many q_noise values as tau_noise values (one per noise level)");
  return s;
}

PipelineStudy buildPipelineStudy(const std::string& text, const std::string& source) {
  const PipelineSettings settings = pipelineSettings(text, source);
  const Scenario base = baseScenario(text, source);
  const LwrParameters plant = loadScenarioModel(base), controller = loadControllerModel(base);
  const Scenario free = obstacleFreeScenario(base);
  checkStart(free, plant, controller);
  const RunResult free_run = simulateRun(free, plant, controller);
  if (!free_run.status.ok()) throw OptionError(source + ": the obstacle-free run failed: " + free_run.status.text());
  PipelineStudy study;
  study.placement.seed = settings.seed;
  study.placement.contacts_per_link = settings.contacts;
  std::vector<std::pair<int, Scenario>> placed;
  for (int link = 1; link <= kNumJoints; ++link)
    for (std::size_t c = 0; c < settings.contacts; ++c) {
      Scenario s;
      const bool ok = placeContact(base, plant, controller, free_run, settings.seed, link, c, s);
      (ok ? study.placement.placed : study.placement.failed)[static_cast<std::size_t>(link - 1)] += 1.0;
      if (ok) placed.emplace_back(link * 100000 + static_cast<int>(c), s);
    }
  if (placed.empty()) throw OptionError(source + ": no contact could be placed; nothing to run");
  const std::size_t levels = settings.tau_noise.size(), total = placed.size() * levels;
  std::vector<GridCase> cases;
  for (const auto& [key, sc] : placed)
    for (std::size_t l = 0; l < levels; ++l) {
      GridCase gc;
      gc.index = cases.size();
      gc.name = caseName(gc.index, total);
      gc.scenario = sc;
      gc.scenario.sensors.tau_noise = settings.tau_noise[l];
      gc.scenario.sensors.q_noise = settings.q_noise[l];
      gc.scenario.name = gc.name;
      validateScenario(gc.scenario);
      const Vec3& center = sc.obstacle.center;
      const int link = key / 100000, contact = key % 100000;
      gc.varied = {{"target_link", std::to_string(link)},
                   {"contact", std::to_string(contact)},
                   {"noise_level", std::to_string(l)},
                   {"sensors.tau_noise", grid::exactText(settings.tau_noise[l])},
                   {"sensors.q_noise", grid::exactText(settings.q_noise[l])},
                   {"obstacle.center", grid::exactText(center.x()) + "," + grid::exactText(center.y()) + "," +
                                           grid::exactText(center.z())}};
      gc.extra_parameters = {{"target_link", static_cast<double>(link)},
                             {"contact", static_cast<double>(contact)},
                             {"noise_level", static_cast<double>(l)}};
      cases.push_back(std::move(gc));
    }
  study.grid = Grid::fromCases(source, text,
                               {"target_link", "contact", "noise_level", "sensors.tau_noise", "sensors.q_noise",
                                "obstacle.center"},
                               std::move(cases));
  return study;
}

PipelineStudyAnalysis finishPipelineStudy(const std::string& output, const PipelinePlacement& placement) {
  const PipelineStudyAnalysis a = analyzePipelineStudy(readSummary(output));
  writePipelineStudy(output, a, placement);
  return a;
}

void printPipelineStudy(std::FILE* out, const PipelineStudyAnalysis& a, const PipelinePlacement& p) {
  std::fprintf(out, "\npipeline study (seed %u, %zu contacts per link); placed per link 1..7:", p.seed,
               p.contacts_per_link);
  for (int k = 0; k < 7; ++k) std::fprintf(out, " %g", p.placed[static_cast<std::size_t>(k)]);
  for (std::size_t l = 0; l < a.confusion.size(); ++l) {
    std::fprintf(out, "\n\nnoise level %zu (tau_noise %g N*m, q_noise %g rad): cases, true link x isolated link\n", l,
                 a.tau_noise_Nm[l], a.q_noise_rad[l]);
    std::fprintf(out, "true\\isolated   0   1   2   3   4   5   6   7  not scored\n");
    for (std::size_t row = 0; row < 7; ++row) {
      std::fprintf(out, "%14zu", row + 1);
      for (double c : a.confusion[l][row]) std::fprintf(out, " %3.0f", c);
      std::fprintf(out, "\n");
    }
    std::fprintf(out, "link  cases scored  isolation  |F-F_f|/|F_f|  point error (m)  classification\n");
    for (const PipelineStudyGroup& g : a.groups)
      if (g.level == static_cast<int>(l))
        std::fprintf(out, "%4s %6.0f %6.0f %10.2f %14.3f %16.4f %15.2f\n",
                     g.link ? std::to_string(g.link).c_str() : "all", g.cases, g.scored_cases, g.isolation_accuracy,
                     g.identification_error_filtered, g.contact_point_error_m, g.classification_accuracy);
  }
  std::fprintf(out, "(medians over the scored cases)\n");
}

}  // namespace lwr
