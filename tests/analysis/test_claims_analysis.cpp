// The claims study's analysis (analysis/claims_analysis.h) on hand-built
// /summary rows: every expected number follows from the rows written here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/claims_analysis.h"

namespace lwr {
namespace {

const std::vector<std::string> kParameters = {"scene", "paper_test", "obstacle.stiffness"};
const std::vector<std::string> kMetrics = {"peak_contact_force_N", "max_position_error_m",
                                           "max_orientation_error_rad", "final_orientation_error_rad",
                                           "relax_time_s", "abort_time_s", "num_impacts", "rest_time_s",
                                           "num_warnings", "peak_contact_link"};
const double kNan = std::nan("");

struct TestRow {
  double force, pos, ori, final_ori = 0.0, relax = kNan, abort = kNan, impacts = 1, rest = kNan, warnings = 0,
                              link = 4;
};

void addScene(H5Summary& s, double scene, double k, const TestRow& t1, const TestRow& t2, const TestRow& t3,
              bool t3_ok = true) {
  const TestRow* tests[3] = {&t1, &t2, &t3};
  for (int i = 0; i < 3; ++i) {
    const TestRow& t = *tests[i];
    H5SummaryRow row;
    row.name = "case-" + std::to_string(s.rows.size());
    row.parameters = {scene, static_cast<double>(i + 1), k};
    row.status = i == 2 && !t3_ok ? RunStatus::failure("diverged") : RunStatus{};
    row.metrics = {t.force, t.pos, t.ori, t.final_ori, t.relax, t.abort, t.impacts, t.rest, t.warnings, t.link};
    s.rows.push_back(row);
  }
}

H5Summary emptySummary() {
  H5Summary s;
  s.parameter_names = kParameters;
  s.metric_names = kMetrics;
  return s;
}

TEST(ClaimsAnalysis, PercentileIsNumpysLinearMethod) {
  // numpy.quantile([4, 1, 3, 2], [0.25, 0.5, 0.75]) = 1.75, 2.5, 3.25: h = 3 p.
  EXPECT_EQ(percentileLinear({4, 1, 3, 2}, 0.25), 1.75);
  EXPECT_EQ(percentileLinear({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_EQ(percentileLinear({4, 1, 3, 2}, 0.75), 3.25);
  EXPECT_EQ(percentileLinear({5.0}, 0.25), 5.0);
  EXPECT_EQ(percentileLinear({1, kNan, 3}, 0.5), 2.0);  // NaN left out
  EXPECT_TRUE(std::isnan(percentileLinear({kNan}, 0.5)));
  EXPECT_EQ(percentileLinear({1, 2, 3}, 1.0), 3.0);
}

TEST(ClaimsAnalysis, RatiosSharesAndGroups) {
  H5Summary s = emptySummary();
  // Scene 0, 2e3 N/m, link 4: relaxing halves the force and quarters the position error,
  // turns 10x more and ends within 1 deg; test 3 aborts at 0.4 s, rests at 0.7 s.
  TestRow a1{100, 0.008, 0.02}, a2{50, 0.002, 0.2, 0.001, 0.35}, a3{60, 0.5, 0.3, 0.2, 0.35, 0.4, 2, 0.7, 1};
  addScene(s, 0, 2e3, a1, a2, a3);
  // Scene 1, exactly 1e4 N/m (the band 1e4-3.16e4), link 5: the force rises, the error falls;
  // test 2 ends 2 deg off (not recovered).
  TestRow b1{100, 0.01, 0.1, 0, kNan, kNan, 1, kNan, 0, 5}, b2{120, 0.005, 0.5, 0.035, 0.3, kNan, 1, kNan, 0, 5};
  addScene(s, 1, 1e4, b1, b2, b2);
  // Scene 2, 1e5 N/m (the last band includes its upper edge): both rise; never relaxed.
  addScene(s, 2, 1e5, TestRow{10, 0.001, 0.01}, TestRow{20, 0.003, 0.01}, TestRow{20, 0.003, 0.01});
  // Scene 3: test 3 failed, so the scene is not compared.
  addScene(s, 3, 5e3, a1, a2, a3, false);
  const ClaimsAnalysis a = analyzeClaims(s);
  ASSERT_EQ(a.scenes.size(), 4u);
  const ClaimsScene& s0 = a.scenes[0];
  EXPECT_TRUE(s0.ok && s0.compared);
  EXPECT_EQ(s0.force_ratio, 0.5);
  EXPECT_EQ(s0.position_error_ratio, 0.25);
  EXPECT_DOUBLE_EQ(s0.orientation_error_ratio, 10.0);
  EXPECT_TRUE(s0.relaxed && s0.orientation_recovered && s0.cuts_force && s0.cuts_position_error);
  EXPECT_EQ(s0.abort_time_s, 0.4);
  EXPECT_DOUBLE_EQ(s0.rest_after_abort_s, 0.3);
  EXPECT_EQ(s0.impacts_test3, 2.0);
  EXPECT_EQ(s0.warnings[2], 1.0);
  EXPECT_EQ(a.scenes[1].link, 5.0);
  EXPECT_FALSE(a.scenes[1].orientation_recovered);  // 0.035 rad > 1 deg
  EXPECT_FALSE(a.scenes[2].relaxed);
  EXPECT_FALSE(a.scenes[3].ok);
  EXPECT_FALSE(a.scenes[3].compared);

  // Groups: all, four half-decade bands, links 4 and 5.
  ASSERT_EQ(a.groups.size(), 7u);
  const ClaimsGroup& all = a.groups[0];
  EXPECT_EQ(all.name, "all");
  EXPECT_EQ(all.scenes, 3u);
  EXPECT_EQ(all.share_cuts_force, 1.0 / 3.0);
  EXPECT_EQ(all.share_cuts_position_error, 2.0 / 3.0);
  EXPECT_EQ(all.share_cuts_both, 1.0 / 3.0);
  EXPECT_EQ(all.share_orientation_recovered, 1.0 / 3.0);
  EXPECT_EQ(all.share_aborted, 1.0 / 3.0);
  EXPECT_EQ(all.share_warned, 1.0 / 3.0);
  EXPECT_EQ(all.force_ratio.median, 1.2);  // of 0.5, 1.2, 2
  EXPECT_DOUBLE_EQ(all.force_ratio.q1, 0.85);  // h = 0.5: 1.2 - 0.7 * 0.5
  EXPECT_EQ(all.position_error_ratio.median, 0.5);
  EXPECT_EQ(a.groups[1].name, "stiffness 1e3-3.16e3");
  EXPECT_EQ(a.groups[1].scenes, 1u);  // scene 0; scene 3 (5e3) is not compared
  EXPECT_EQ(a.groups[2].scenes, 0u);
  EXPECT_TRUE(std::isnan(a.groups[2].share_cuts_force));
  EXPECT_EQ(a.groups[3].name, "stiffness 1e4-3.16e4");
  EXPECT_EQ(a.groups[3].scenes, 1u);  // scene 1 at exactly 1e4
  EXPECT_EQ(a.groups[4].scenes, 1u);  // scene 2 at exactly 1e5
  EXPECT_EQ(a.groups[5].name, "link 4");
  EXPECT_EQ(a.groups[5].scenes, 2u);
  EXPECT_EQ(a.groups[6].name, "link 5");
  EXPECT_EQ(a.groups[6].share_cuts_position_error, 1.0);
  EXPECT_EQ(a.groups[6].share_cuts_force, 0.0);
}

TEST(ClaimsAnalysis, MissingColumnIsNamed) {
  H5Summary s = emptySummary();
  s.parameter_names = {"paper_test", "obstacle.stiffness"};
  try {
    analyzeClaims(s);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'scene'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lwr
