// The collision pipeline's scores (analysis/pipeline_metrics.h) on a
// hand-built record whose answers follow from the definitions: which ticks
// are scored, the most distal link of a two-link contact, the unobservable
// contact counted apart, and the observer's filter in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/pipeline_metrics.h"
#include "tests/analysis/synthetic_run.h"

namespace lwr {
namespace {

TEST(PipelineMetrics, LinearQuantileIsNumpysDefault) {
  EXPECT_DOUBLE_EQ(linearQuantile({4, 1, 3, 2}, 0.5), 2.5);  // numpy.quantile([1,2,3,4], 0.5)
  EXPECT_DOUBLE_EQ(linearQuantile({4, 1, 3, 2}, 0.9), 3.7);  // 3 + 0.7 (4 - 3)
  EXPECT_DOUBLE_EQ(linearQuantile({7}, 0.9), 7.0);
  EXPECT_TRUE(std::isnan(linearQuantile({}, 0.5)));
}

TEST(PipelineMetrics, ScoresFollowTheirDefinitions) {
  const std::size_t n = 20;
  RunResult run = test::quietRun(n);
  run.isolated_link.assign(n, 0);
  run.force_estimate.assign(n, Vec3::Zero());
  run.contact_point_estimate.assign(n, Vec3::Zero());
  const Vec3 F(6.0, 0.0, -8.0), F5(0.0, 3.0, 4.0);
  const Vec3 p4(0.5, 0.0, 0.5), p5(0.6, 0.1, 0.4), off(0.003, 0.0, 0.004);  // |off| = 5 mm
  std::vector<bool> detect(n, false);
  for (std::size_t k = 5; k <= 15; ++k) {  // link 4 from tick 5, seen by the joints
    run.contact_force[k][3] = F;
    run.contact_point[k][3] = p4;
    run.tau_ext[k][0] = 1.0;
  }
  for (std::size_t k = 7; k <= 15; ++k) detect[k] = true;
  for (std::size_t k = 7; k <= 11; ++k) run.isolated_link[k] = 4, run.force_estimate[k] = F;
  for (std::size_t k = 12; k <= 14; ++k) run.isolated_link[k] = 3, run.force_estimate[k] = 2.0 * F;
  for (std::size_t k = 7; k <= 14; ++k) run.contact_point_estimate[k] = p4 + off;
  run.contact_force[15][4] = F5;  // tick 15: links 4 and 5, the estimate the distal one
  run.contact_point[15][4] = p5;
  run.isolated_link[15] = 5;
  run.contact_point_estimate[15] = p5 + off;
  for (std::size_t k = 17; k <= 18; ++k) {  // link 1 through joint 1's axis: tau_ext = 0
    run.contact_force[k][0] = Vec3(1.0, 0.0, 0.0);
    detect[k] = true;
    run.isolated_link[k] = 2;
  }
  MetricsContext ctx = test::testContext();
  ctx.observer_K_I_per_s = Vec7::Constant(100.0);
  const MetricList m = pipelineMetrics(run, ctx, detect);

  EXPECT_DOUBLE_EQ(test::metric(m, "isolation_ticks"), 9.0);  // ticks 7..15
  EXPECT_DOUBLE_EQ(test::metric(m, "isolation_accuracy"), 6.0 / 9.0);
  EXPECT_DOUBLE_EQ(test::metric(m, "unobservable_contact_ticks"), 2.0);
  // ‖F̂ − F‖/‖F‖: 0 on 7..11, 1 on 12..14 (2F), 1 on 15 (F̂ = 0 against link 5's force).
  const std::vector<double> err = {0, 0, 0, 0, 0, 1, 1, 1, 1};
  EXPECT_DOUBLE_EQ(test::metric(m, "identification_error_median"), linearQuantile(err, 0.5));
  EXPECT_DOUBLE_EQ(test::metric(m, "identification_error_p90"), linearQuantile(err, 0.9));
  // A step F at tick k0 (F_{k0−1} = 0) through F_f,k = d F_f,k−1 + (1 − d)(F_k−1 + F_k)/2:
  // F_f,k = F (1 − g), g = d^(k−k0) (1 + d)/2, d = exp(−K_I Δt).
  const double d = std::exp(-100.0 * test::kDt);
  auto g = [&](int m_ticks) { return std::pow(d, m_ticks) * (1.0 + d) / 2.0; };
  std::vector<double> ferr;
  for (int k = 7; k <= 11; ++k) ferr.push_back(g(k - 5) / (1.0 - g(k - 5)));                  // F̂ = F
  for (int k = 12; k <= 14; ++k) ferr.push_back((1.0 + g(k - 5)) / (1.0 - g(k - 5)));          // F̂ = 2F
  ferr.push_back(1.0);                                                                         // F̂ = 0
  EXPECT_NEAR(test::metric(m, "identification_error_filtered_median"), linearQuantile(ferr, 0.5), 1e-12);
  EXPECT_NEAR(test::metric(m, "identification_error_filtered_p90"), linearQuantile(ferr, 0.9), 1e-12);
  EXPECT_NEAR(test::metric(m, "contact_point_error_m"), 0.005, 1e-15);
}

// The classification score against the scenario's labels, and the modes of
// the true and the isolated link, over the same scored ticks as isolation.
TEST(PipelineMetrics, ClassificationAgainstTheObstacleLabels) {
  const std::size_t n = 12;
  RunResult run = test::quietRun(n);
  run.isolated_link.assign(n, 0);
  run.force_estimate.assign(n, Vec3::Zero());
  run.contact_point_estimate.assign(n, Vec3::Zero());
  run.contact_class.assign(n, 0);
  ObstacleVec3 none;
  none.fill(Vec3::Zero());
  run.obstacle_force.assign(n, none);
  std::vector<bool> detect(n, false);
  for (std::size_t k = 2; k <= 10; ++k) {
    run.contact_force[k][3] = Vec3(0, 0, 5);
    run.tau_ext[k][1] = 1.0;
    run.obstacle_force[k][1] = Vec3(0, 0, 5);  // obstacle 2 touches link 4
    detect[k] = k >= 3;
    run.isolated_link[k] = k >= 3 ? (k <= 7 ? 4 : 5) : 0;
    run.contact_class[k] = k >= 3 ? (k <= 8 ? 2 : 1) : 0;
  }
  run.obstacle_force[10][0] = Vec3(0, 0, 1);  // tick 10: obstacle 1 (accidental) touches too
  MetricsContext ctx = test::testContext();
  ctx.obstacle_intentional[1] = true;
  const MetricList m = pipelineMetrics(run, ctx, detect);
  // Scored ticks 3..10 (8): class 2 right on 3..8 (6), 1 wrong on 9, 1 right on 10 (an accidental obstacle touches).
  EXPECT_DOUBLE_EQ(test::metric(m, "isolation_ticks"), 8.0);
  EXPECT_DOUBLE_EQ(test::metric(m, "classification_accuracy"), 7.0 / 8.0);
  EXPECT_DOUBLE_EQ(test::metric(m, "true_link_mode"), 4.0);
  EXPECT_DOUBLE_EQ(test::metric(m, "isolated_link_mode"), 4.0);  // 4 on 3..7 (5 ticks), 5 on 8..10 (3)
  ctx.obstacle_intentional[1] = false;  // unlabelled: every scored tick should be class 1
  EXPECT_DOUBLE_EQ(test::metric(pipelineMetrics(run, ctx, detect), "classification_accuracy"), 2.0 / 8.0);
  run.contact_class.clear();  // a file from before the classification
  const MetricList old = pipelineMetrics(run, ctx, detect);
  EXPECT_TRUE(std::isnan(test::metric(old, "classification_accuracy")));
  EXPECT_DOUBLE_EQ(test::metric(old, "isolation_accuracy"), 5.0 / 8.0);
}

TEST(PipelineMetrics, NaNWithoutTheEstimatesOrTheGain) {
  RunResult run = test::quietRun(10);  // no isolated_link rows: a file from before the pipeline
  const MetricList m = pipelineMetrics(run, test::testContext(), std::vector<bool>(10, true));
  EXPECT_TRUE(std::isnan(test::metric(m, "isolation_accuracy")));
  EXPECT_TRUE(std::isnan(test::metric(m, "contact_point_error_m")));
  run.isolated_link.assign(10, 4);
  run.force_estimate.assign(10, Vec3(1, 0, 0));
  run.contact_point_estimate.assign(10, Vec3::Zero());
  for (std::size_t k = 0; k < 10; ++k) run.contact_force[k][3] = Vec3(1, 0, 0), run.tau_ext[k][1] = 0.5;
  const MetricList m2 = pipelineMetrics(run, test::testContext(), std::vector<bool>(10, true));  // K_I NaN
  EXPECT_DOUBLE_EQ(test::metric(m2, "isolation_accuracy"), 1.0);
  EXPECT_DOUBLE_EQ(test::metric(m2, "identification_error_median"), 0.0);
  EXPECT_TRUE(std::isnan(test::metric(m2, "identification_error_filtered_median")));
}

}  // namespace
}  // namespace lwr
