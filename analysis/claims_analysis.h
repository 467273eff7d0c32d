#pragma once
// The claims study's analysis (lwr-batch --study claims, docs/studies.md
// "The paper's claims across random scenes"): from the /summary rows of the
// paper's three tests per scene (columns scene, paper_test,
// obstacle.stiffness and the metrics of docs/schema.md) to one row per scene
// and the summaries of docs/schema.md, "/study/claims". Pure: it reads the
// rows it is given and nothing else, so a script can recompute every value
// from /summary alone (tests/apps/test_claims_study.py does, with numpy).
//
// Per scene (test 2 over test 1 unless said otherwise):
//   force_ratio, position_error_ratio, orientation_error_ratio: the ratios
//     of peak_contact_force_N, max_position_error_m, max_orientation_error_rad;
//   relaxed: test 2 has a relax_time_s; orientation_recovered: relaxed and
//     test 2's final_orientation_error_rad < 1° (the tolerance of task_completed);
//   test 3's abort_time_s, num_impacts and rest_after_abort_s = rest_time_s −
//     abort_time_s; the warnings of each test; link: test 1's peak_contact_link.
// A scene is compared when its three tests are ok and the force and position
// ratios are finite; the shares and quantiles are over the compared scenes of
// a group ("all", a stiffness band, the link of test 1's peak force).
// Quantiles are numpy's default ("linear"): h = (n − 1) p, interpolated
// between the sorted values at floor(h) and floor(h) + 1 exactly as
// numpy.percentile does it (for a fraction t >= 0.5 from the upper value).
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/hdf5_reader.h"

namespace lwr {

// One scene's values; NaN where they do not apply.
struct ClaimsScene {
  double scene = 0.0;        // the generator's scene index
  double stiffness_N_per_m = 0.0;
  double link = 0.0;         // test 1's peak_contact_link (NaN without contact)
  bool ok = false;           // all three tests present with status ok
  bool compared = false;
  double peak_force_N[3], max_position_error_m[3], max_orientation_error_rad[3];
  double force_ratio = 0.0, position_error_ratio = 0.0, orientation_error_ratio = 0.0;
  bool relaxed = false, orientation_recovered = false;
  double final_orientation_error_test2_rad = 0.0;
  double abort_time_s = 0.0, impacts_test3 = 0.0, rest_after_abort_s = 0.0;
  double warnings[3];        // num_warnings of tests 1, 2, 3
  bool cuts_force = false, cuts_position_error = false;  // ratio < 1
};

struct Quartiles {
  double q1 = 0.0, median = 0.0, q3 = 0.0;
};

// One group's summary.
struct ClaimsGroup {
  std::string name;         // "all", "stiffness 1e3-3.16e3", "link 4"
  std::string kind;         // "all", "stiffness", "link"
  double lo = 0.0, hi = 0.0;  // stiffness band [lo, hi) (the last band includes hi), or the link twice
  std::size_t scenes = 0;   // compared scenes in the group
  double share_cuts_force = 0.0, share_cuts_position_error = 0.0, share_cuts_both = 0.0;
  double share_orientation_recovered = 0.0, share_aborted = 0.0, share_warned = 0.0;
  Quartiles force_ratio, position_error_ratio, orientation_error_ratio, rest_after_abort_s;
};

struct ClaimsAnalysis {
  std::vector<ClaimsScene> scenes;  // ascending scene index
  std::vector<ClaimsGroup> groups;  // all, the stiffness bands, the links (ascending)
};

inline constexpr double kRecoveredOrientationRad = 0.017453292519943295;  // 1°: task_completed's tolerance
// Stiffness band edges (N/m): half decades from 1e3 to 1e5.
std::vector<double> claimsStiffnessEdges();

// numpy.percentile(values, 100 p) (method "linear") of the finite values; NaN when there are none.
double percentileLinear(std::vector<double> values, double p);

// The analysis of a claims study's /summary (columns scene, paper_test,
// obstacle.stiffness). Throws std::runtime_error naming a missing column.
ClaimsAnalysis analyzeClaims(const H5Summary& summary);

}  // namespace lwr
