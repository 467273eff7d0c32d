// The claims study's group in a finished batch file (experiments/io/claims_hdf5.h).
#include "experiments/io/claims_hdf5.h"

#include <filesystem>
#include <functional>
#include <stdexcept>

#include "experiments/io/atomic_file.h"
#include "experiments/io/hdf5_file_parts.h"
#include "experiments/io/hdf5_objects.h"

namespace lwr {
namespace {

using h5::Handle;

constexpr const char* kDescription =
    "lwr-batch --study claims: the paper's three tests on random feasible scenes (docs/studies.md); "
    "`scenes`: one row per scene, `groups`: the summaries (docs/schema.md, /study/claims)";

// A float64 column of the scene table from one value per scene.
void sceneColumn(h5::Table& t, const std::vector<ClaimsScene>& scenes, const std::string& name,
                 const std::function<double(const ClaimsScene&)>& value) {
  std::vector<double> v;
  v.reserve(scenes.size());
  for (const ClaimsScene& s : scenes) v.push_back(value(s));
  t.addDouble(name, std::move(v));
}

void writeScenes(hid_t loc, const std::vector<ClaimsScene>& scenes) {
  h5::Table t(scenes.size());
  using S = const ClaimsScene&;
  sceneColumn(t, scenes, "scene", [](S s) { return s.scene; });
  sceneColumn(t, scenes, "stiffness_N_per_m", [](S s) { return s.stiffness_N_per_m; });
  sceneColumn(t, scenes, "link", [](S s) { return s.link; });
  sceneColumn(t, scenes, "ok", [](S s) { return s.ok ? 1.0 : 0.0; });
  sceneColumn(t, scenes, "compared", [](S s) { return s.compared ? 1.0 : 0.0; });
  for (int k = 0; k < 3; ++k) {
    const std::string test = "test" + std::to_string(k + 1);
    sceneColumn(t, scenes, "peak_force_" + test + "_N", [k](S s) { return s.peak_force_N[k]; });
    sceneColumn(t, scenes, "max_position_error_" + test + "_m", [k](S s) { return s.max_position_error_m[k]; });
    sceneColumn(t, scenes, "max_orientation_error_" + test + "_rad",
                [k](S s) { return s.max_orientation_error_rad[k]; });
  }
  sceneColumn(t, scenes, "force_ratio", [](S s) { return s.force_ratio; });
  sceneColumn(t, scenes, "position_error_ratio", [](S s) { return s.position_error_ratio; });
  sceneColumn(t, scenes, "orientation_error_ratio", [](S s) { return s.orientation_error_ratio; });
  sceneColumn(t, scenes, "cuts_force", [](S s) { return s.cuts_force ? 1.0 : 0.0; });
  sceneColumn(t, scenes, "cuts_position_error", [](S s) { return s.cuts_position_error ? 1.0 : 0.0; });
  sceneColumn(t, scenes, "cuts_both", [](S s) { return s.cuts_force && s.cuts_position_error ? 1.0 : 0.0; });
  sceneColumn(t, scenes, "relaxed", [](S s) { return s.relaxed ? 1.0 : 0.0; });
  sceneColumn(t, scenes, "final_orientation_error_test2_rad",
              [](S s) { return s.final_orientation_error_test2_rad; });
  sceneColumn(t, scenes, "orientation_recovered", [](S s) { return s.orientation_recovered ? 1.0 : 0.0; });
  sceneColumn(t, scenes, "abort_time_test3_s", [](S s) { return s.abort_time_s; });
  sceneColumn(t, scenes, "impacts_test3", [](S s) { return s.impacts_test3; });
  sceneColumn(t, scenes, "rest_after_abort_test3_s", [](S s) { return s.rest_after_abort_s; });
  for (int k = 0; k < 3; ++k)
    sceneColumn(t, scenes, "warnings_test" + std::to_string(k + 1), [k](S s) { return s.warnings[k]; });
  t.write(loc, "scenes", "one row per scene: test 2 / test 1 ratios, test 3's abort, warnings (docs/schema.md)");
}

void groupColumn(h5::Table& t, const std::vector<ClaimsGroup>& groups, const std::string& name,
                 const std::function<double(const ClaimsGroup&)>& value) {
  std::vector<double> v;
  for (const ClaimsGroup& g : groups) v.push_back(value(g));
  t.addDouble(name, std::move(v));
}

void quartileColumns(h5::Table& t, const std::vector<ClaimsGroup>& groups, const std::string& name,
                     Quartiles ClaimsGroup::*member) {
  groupColumn(t, groups, name + "_q1", [member](const ClaimsGroup& g) { return (g.*member).q1; });
  groupColumn(t, groups, name + "_median", [member](const ClaimsGroup& g) { return (g.*member).median; });
  groupColumn(t, groups, name + "_q3", [member](const ClaimsGroup& g) { return (g.*member).q3; });
}

void writeGroups(hid_t loc, const std::vector<ClaimsGroup>& groups) {
  h5::Table t(groups.size());
  std::vector<std::string> names, kinds;
  for (const ClaimsGroup& g : groups) {
    names.push_back(g.name);
    kinds.push_back(g.kind);
  }
  t.addString("group", names, h5::kMinKindWidth);
  t.addString("kind", kinds, h5::kMinKindWidth);
  using G = const ClaimsGroup&;
  groupColumn(t, groups, "lo", [](G g) { return g.lo; });
  groupColumn(t, groups, "hi", [](G g) { return g.hi; });
  groupColumn(t, groups, "scenes", [](G g) { return static_cast<double>(g.scenes); });
  groupColumn(t, groups, "share_cuts_force", [](G g) { return g.share_cuts_force; });
  groupColumn(t, groups, "share_cuts_position_error", [](G g) { return g.share_cuts_position_error; });
  groupColumn(t, groups, "share_cuts_both", [](G g) { return g.share_cuts_both; });
  groupColumn(t, groups, "share_orientation_recovered", [](G g) { return g.share_orientation_recovered; });
  groupColumn(t, groups, "share_aborted", [](G g) { return g.share_aborted; });
  groupColumn(t, groups, "share_warned", [](G g) { return g.share_warned; });
  quartileColumns(t, groups, "force_ratio", &ClaimsGroup::force_ratio);
  quartileColumns(t, groups, "position_error_ratio", &ClaimsGroup::position_error_ratio);
  quartileColumns(t, groups, "orientation_error_ratio", &ClaimsGroup::orientation_error_ratio);
  quartileColumns(t, groups, "rest_after_abort_test3_s", &ClaimsGroup::rest_after_abort_s);
  t.write(loc, "groups", "summaries over the compared scenes: all, stiffness bands, links (docs/schema.md)");
}

void writeAttributes(hid_t g, const ClaimsAnalysis& a, const ClaimsGeneration& gen) {
  std::size_t ok = 0, compared = 0;
  for (const ClaimsScene& s : a.scenes) {
    ok += s.ok;
    compared += s.compared;
  }
  auto num = [g](const std::string& name, double v) { h5::writeAttribute(g, name, AttributeValue(v)); };
  h5::writeStringAttribute(g, "description", kDescription);
  num("seed", gen.seed);
  num("scenes_requested", static_cast<double>(gen.scenes_requested));
  num("scenes_generated", static_cast<double>(gen.scenes_generated));
  num("scenes_not_generated", static_cast<double>(gen.scenes_requested - gen.scenes_generated));
  num("attempts", static_cast<double>(gen.attempts));
  for (const auto& [reason, count] : gen.rejected) num("rejected_" + reason, static_cast<double>(count));
  num("scenes_run", static_cast<double>(a.scenes.size()));
  num("scenes_ok", static_cast<double>(ok));
  num("scenes_compared", static_cast<double>(compared));
  num("stiffness_min_N_per_m", gen.stiffness_min_N_per_m);
  num("stiffness_max_N_per_m", gen.stiffness_max_N_per_m);
  h5::writeStringAttribute(g, "stiffness_distribution",
                           "log-uniform per scene: k = 10^(log10 k_min + u (log10 k_max - log10 k_min)), "
                           "u from std::mt19937_64 seeded by std::seed_seq{seed, scene, 1}");
  num("orientation_recovered_below_rad", kRecoveredOrientationRad);
}

// Adds /study/claims to `file` (a copy of the batch's output). Every handle is
// closed (files and datasets flushed first) before it returns or throws.
void writeGroup(const std::string& file, const ClaimsAnalysis& a, const ClaimsGeneration& gen) {
  Handle f(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), h5::flushAndCloseFile, "cannot open '" + file + "'");
  {
    const Handle study = h5::createGroup(f.id(), "study");
    const Handle claims = h5::createGroup(study.id(), "claims");
    writeAttributes(claims.id(), a, gen);
    writeScenes(claims.id(), a.scenes);
    writeGroups(claims.id(), a.groups);
    const Handle timing(H5Gopen2(f.id(), "timing", H5P_DEFAULT), H5Gclose, "no /timing group");
    h5::writeAttribute(timing.id(), "claims_scene_generation_s", AttributeValue(gen.generation_wall_s));
  }
  h5::check(f.close(), "cannot close (flush) '" + file + "'");
}

}  // namespace

// Through the writers' durable path (experiments/io/hdf5_file_parts.h,
// writeDurably): a copy of the output gets the group and replaces it, so a
// failure (a full disk included) leaves the output as the batch wrote it.
void writeClaimsStudy(const std::string& path, const ClaimsAnalysis& analysis, const ClaimsGeneration& gen) {
  h5::writeDurably(path, "writing /study/claims", [&](const std::string& tmp) {
    std::filesystem::copy_file(path, tmp, std::filesystem::copy_options::overwrite_existing);
    writeGroup(tmp, analysis, gen);
  });
}

}  // namespace lwr
