// The collision pipeline (strategies/collision_pipeline.h) against ground
// truth: a static frictionless force f·n of known magnitude at a known point
// of a link capsule, whose residual is exactly r = J_c(p)ᵀ F (eq. 4; the
// point Jacobian is checked against Simbody in tests/model/). Per link 2..7,
// random configurations and random exposed surface points.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "model/jacobian.h"
#include "model/kinematics.h"
#include "strategies/collision_monitor.h"
#include "strategies/collision_pipeline.h"
#include "tests/test_util.h"

namespace lwr {
namespace {

const Vec7 kRLow = (Vec7() << 2, 2, 1, 1, 1, 0.4, 0.4).finished();  // the default monitor.r_low

struct TruthContact {
  int link = 0;  // 0-based
  Vec3 p = Vec3::Zero(), F = Vec3::Zero();
};

// A point on link k's capsule surface, drawn uniformly over its axis and
// around it (the caps: a direction in their half-space), outward normal n,
// with a force of magnitude f against it; false when the point is inside
// another link's capsule (no obstacle can touch it there).
bool drawContact(test::StateSampler& rng, const WorldCapsules& caps, int k, double f, TruthContact& out) {
  const WorldCapsule& c = caps[static_cast<std::size_t>(k)];
  const Vec3 ab = c.b - c.a;
  const double L = ab.norm();
  Vec3 n;
  for (;;) {  // uniform direction
    n = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (n.norm() > 0.1 && n.norm() <= 1.0) break;
  }
  n.normalize();
  Vec3 centre = c.a;
  if (L > 0) {
    const Vec3 u = ab / L;
    const double s = rng.uniform(-0.1 * L, 1.1 * L);  // beyond [0, L]: a cap
    if (s <= 0) {
      if (n.dot(u) > 0) n = -n;
    } else if (s >= L) {
      centre = c.b;
      if (n.dot(u) < 0) n = -n;
    } else {
      centre = c.a + s * u;
      n = (n - n.dot(u) * u).normalized();
    }
  }
  out.link = k;
  out.p = centre + c.radius_m * n;
  out.F = -f * n;
  return !insideOtherCapsule(caps, k, out.p);
}

Vec7 residualOf(const Data& d, const std::vector<TruthContact>& contacts) {
  Vec7 r = Vec7::Zero();
  for (const TruthContact& c : contacts) r += linkPointJacobian(d, c.link, c.p).transpose() * c.F;
  return r;
}

struct LinkScores {
  int samples = 0, right = 0, ties = 0, exact_ties = 0;
  std::vector<double> point_err, force_err;
};

// Random single contacts on link k (0-based), f in [10, 60] N, the default
// thresholds; only samples the monitor would detect.
LinkScores scoreLink(int k, const PipelineConfig& config, int wanted) {
  const LwrParameters& params = test::defaultParams();
  const Model model = buildModel(params);
  test::StateSampler rng(params, 100u + static_cast<unsigned>(k));
  LinkScores s;
  Data d;
  while (s.samples < wanted) {
    forwardKinematics(model, d, rng.next().q);
    const WorldCapsules caps = placeCapsules(model, d, params.capsules);
    TruthContact truth;
    if (!drawContact(rng, caps, k, rng.uniform(10, 60), truth)) continue;
    const Vec7 r = residualOf(d, {truth});
    if (!(r.cwiseAbs().array() > kRLow.array()).any()) continue;  // not detected
    ++s.samples;
    const PipelineEstimate est = estimateContact(config, model, d, params.capsules, r, kRLow);
    if (est.link != k + 1) {
      // A miss is a documented tie: the chosen (more proximal) link explains r within the margin.
      s.ties += est.link < k + 1 && est.fit_error <= config.isolation_margin + 1e-9;
      s.exact_ties += est.link < k + 1 && est.fit_error < 1e-6;
      continue;
    }
    ++s.right;
    s.point_err.push_back((est.point_m - truth.p).norm());
    s.force_err.push_back((est.force_N - truth.F).norm() / truth.F.norm());
  }
  return s;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e300 : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Exact data and a margin of (nearly) 0: links 4..7 are identifiable from r
// (docs/pipeline.md, "What r can tell") except for forces whose line passes
// through a point where the axes of the joints beyond a more proximal link
// meet (link 4's cap at the elbow: joints 3 and 4 see nothing, and link 2
// explains r exactly); those are exact ties and rare. The plain
// pseudo-inverse gives F back.
TEST(CollisionPipeline, SingleContactOnEachLinkFourToSevenIsIsolatedLocalisedAndIdentified) {
  PipelineConfig config;
  config.damping = 0.0;
  config.isolation_margin = 1e-6;
  for (int k = 3; k < kNumJoints; ++k) {
    const LinkScores s = scoreLink(k, config, 200);
    SCOPED_TRACE("link " + std::to_string(k + 1));
    EXPECT_EQ(s.right + s.exact_ties, s.samples);
    EXPECT_GE(s.right, 0.95 * s.samples);
    EXPECT_LT(quantile(s.point_err, 1.0), 1e-4);  // 0.1 mm at every sample
    EXPECT_LT(quantile(s.force_err, 1.0), 1e-3);  // 0.1 %
  }
}

// The default margin (0.5 threshold units) prefers the more proximal link
// when it explains r nearly as well: every miss is such a tie, and where the
// link is right the point and force are as exact as above.
TEST(CollisionPipeline, DefaultMarginMissesOnlyProximalTies) {
  PipelineConfig config;
  config.damping = 0.0;
  for (int k = 3; k < kNumJoints; ++k) {
    const LinkScores s = scoreLink(k, config, 200);
    SCOPED_TRACE("link " + std::to_string(k + 1));
    EXPECT_EQ(s.samples - s.right, s.ties);
    EXPECT_GE(s.right, s.samples / 2);
    EXPECT_LT(quantile(s.point_err, 1.0), 1e-4);
    EXPECT_LT(quantile(s.force_err, 1.0), 1e-3);
  }
}

// Links 2 and 3 lie on one line, joint 3's axis through the shoulder, so a
// frictionless force on either gives torques on joints 1 and 2 only, s·(z_i ×
// z_2)·F for the axis point at s from the shoulder: a force F·s/s' at s' on
// link 2 gives the same r. The isolation reports link 2 for both (the tie
// goes to the proximal link), and that fit reproduces r exactly.
TEST(CollisionPipeline, LinksTwoAndThreeAreOneLineAndReportedAsLinkTwo) {
  const LwrParameters& params = test::defaultParams();
  const Model model = buildModel(params);
  PipelineConfig config;
  for (int k : {1, 2}) {
    test::StateSampler rng(params, 7u + static_cast<unsigned>(k));
    Data d;
    for (int n = 0; n < 100;) {
      forwardKinematics(model, d, rng.next().q);
      const WorldCapsules caps = placeCapsules(model, d, params.capsules);
      TruthContact truth;
      if (!drawContact(rng, caps, k, rng.uniform(10, 60), truth)) continue;
      const Vec7 r = residualOf(d, {truth});
      if (!(r.cwiseAbs().array() > kRLow.array()).any()) continue;
      ++n;
      EXPECT_NEAR(r.tail<5>().norm(), 0.0, 1e-12 * r.norm());  // joints 3..7 see nothing
      const PipelineEstimate est = estimateContact(config, model, d, params.capsules, r, kRLow);
      EXPECT_EQ(est.link, 2) << "true link " << k + 1;
      EXPECT_LT(est.fit_error, 1e-6);
      // F̂ at the fitted point reproduces r (a damping far below the lever arms).
      PipelineConfig tiny = config;
      tiny.damping = 1e-7;
      const PipelineEstimate e2 = estimateContact(tiny, model, d, params.capsules, r, kRLow);
      const Vec7 fitted = linkPointJacobian(d, 1, e2.point_m).transpose() * e2.force_N;
      EXPECT_LT((fitted - r).norm(), 1e-6 * r.norm());
    }
  }
}

// A frictionless force on link 1 passes through joint 1's axis: r = 0, the
// contact no residual can see (scored apart, analysis/pipeline_metrics.h).
TEST(CollisionPipeline, LinkOneContactsAreUnobservable) {
  const LwrParameters& params = test::defaultParams();
  const Model model = buildModel(params);
  test::StateSampler rng(params, 5u);
  Data d;
  for (int n = 0; n < 100;) {
    forwardKinematics(model, d, rng.next().q);
    const WorldCapsules caps = placeCapsules(model, d, params.capsules);
    TruthContact truth;
    if (!drawContact(rng, caps, 0, 50.0, truth)) continue;
    ++n;
    EXPECT_LT(residualOf(d, {truth}).norm(), 1e-12 * 50.0);
  }
}

// Where the rows determine the wrench (link 7: 7 joints, 6 unknowns), its line
// of action from (J_wᵀ)⁺ r, J_w = [J_v; J_ω] at the wrist centre, must hold
// the localised point: (p̂ − o) × F = m.
TEST(CollisionPipeline, LinkSevenPointLiesOnTheWrenchLineOfAction) {
  const LwrParameters& params = test::defaultParams();
  const Model model = buildModel(params);
  test::StateSampler rng(params, 77u);
  PipelineConfig config;
  config.isolation_margin = 1e-6;
  Data d;
  for (int n = 0; n < 100;) {
    forwardKinematics(model, d, rng.next().q);
    const WorldCapsules caps = placeCapsules(model, d, params.capsules);
    TruthContact truth;
    if (!drawContact(rng, caps, 6, rng.uniform(10, 60), truth)) continue;
    const Vec7 r = residualOf(d, {truth});
    if (!(r.cwiseAbs().array() > kRLow.array()).any()) continue;
    const PipelineEstimate est = estimateContact(config, model, d, params.capsules, r, kRLow);
    if (est.link != 7) continue;
    ++n;
    const Vec3 o = d.oMj[6].p;
    Mat6x7 Jw = Mat6x7::Zero();
    for (int i = 0; i < kNumJoints; ++i) {
      Jw.block<3, 1>(0, i) = d.oMj[i].R.col(2).cross(o - d.oMj[i].p);
      Jw.block<3, 1>(3, i) = d.oMj[i].R.col(2);
    }
    const Vec6 wrench = Jw.transpose().completeOrthogonalDecomposition().solve(r);
    const Vec3 F = wrench.head<3>(), m = wrench.tail<3>();
    EXPECT_LT(((est.point_m - o).cross(F) - m).norm() / F.norm(), 1e-6);  // m: distance from the line
    EXPECT_LT((F - truth.F).norm(), 1e-9 * truth.F.norm());
  }
}

// Two simultaneous forces, on links 4 and 7, with link 7's seen by joint 6:
// the estimate is mostly the more distal link (the scoring rule,
// docs/pipeline.md), link 6 only as a tie within the margin, and the fit of
// one point force explains r worse than link 7's force alone (its error says
// that one force does not explain r).
TEST(CollisionPipeline, TwoContactsGiveTheMoreDistalLink) {
  const LwrParameters& params = test::defaultParams();
  const Model model = buildModel(params);
  test::StateSampler rng(params, 47u);
  PipelineConfig config;
  Data d;
  int n = 0, distal = 0;
  while (n < 100) {
    forwardKinematics(model, d, rng.next().q);
    const WorldCapsules caps = placeCapsules(model, d, params.capsules);
    TruthContact a, b;
    if (!drawContact(rng, caps, 3, rng.uniform(10, 60), a) || !drawContact(rng, caps, 6, rng.uniform(10, 60), b))
      continue;
    const Vec7 r = residualOf(d, {a, b});
    if (std::abs(r[5]) <= kRLow[5]) continue;
    ++n;
    const PipelineEstimate est = estimateContact(config, model, d, params.capsules, r, kRLow);
    distal += est.link == 7;
    EXPECT_GE(est.link, 6);  // j* >= 6: only links 6 and 7 can explain r_6
    if (est.link == 6) {     // then link 7's fit is no better by more than the margin
      const Vec7 w = kRLow.cwiseInverse();
      EXPECT_LE(est.fit_error, fitContactOnLink(d, caps, 6, r, w).error + config.isolation_margin);
    }
    const PipelineEstimate alone = estimateContact(config, model, d, params.capsules, residualOf(d, {b}), kRLow);
    if (alone.link == 7) {
      EXPECT_GT(est.fit_error, alone.fit_error);
    }
  }
  EXPECT_GE(distal, 80);
}

// Identification and localisation with a second, weaker contact: a force on
// link 7 and one of ε times its magnitude on link 4. At ε = 0 the estimate
// is link 7's force and point (one exact fit); the estimator is smooth near
// that fit, so its error grows in proportion to the second force (first
// order in ε): ten times the force, about ten times the error.
TEST(CollisionPipeline, ASecondWeakerContactMovesTheEstimateInProportion) {
  const LwrParameters& params = test::defaultParams();
  const Model model = buildModel(params);
  test::StateSampler rng(params, 53u);
  PipelineConfig config;
  config.damping = 0.0;  // the plain pseudo-inverse: exact at ε = 0, no damping bias to hide the growth
  Data d;
  const double eps[] = {0.0, 0.003, 0.03};
  std::vector<double> force_err[3], point_err[3];
  int n = 0;
  while (n < 60) {
    forwardKinematics(model, d, rng.next().q);
    const WorldCapsules caps = placeCapsules(model, d, params.capsules);
    TruthContact a, b;
    const double f = rng.uniform(20, 60);
    if (!drawContact(rng, caps, 3, f, a) || !drawContact(rng, caps, 6, f, b)) continue;
    if (!(residualOf(d, {b}).cwiseAbs().array() > kRLow.array()).any()) continue;
    const PipelineEstimate alone = estimateContact(config, model, d, params.capsules, residualOf(d, {b}), kRLow);
    if (alone.link != 7) continue;  // a documented tie: not this test's subject
    ++n;
    for (int k = 0; k < 3; ++k) {
      TruthContact weak = a;
      weak.F *= eps[k];
      const PipelineEstimate est = estimateContact(config, model, d, params.capsules, residualOf(d, {b, weak}), kRLow);
      force_err[k].push_back(est.link == 7 ? (est.force_N - b.F).norm() / b.F.norm() : 1e300);
      point_err[k].push_back(est.link == 7 ? (est.point_m - b.p).norm() : 1e300);
    }
  }
  EXPECT_LT(quantile(force_err[0], 1.0), 1e-3);  // one contact: within 0.1 % and 0.1 mm (as above)
  EXPECT_LT(quantile(point_err[0], 1.0), 1e-4);
  const double force_ratio = quantile(force_err[2], 0.5) / quantile(force_err[1], 0.5);
  const double point_ratio = quantile(point_err[2], 0.5) / quantile(point_err[1], 0.5);
  EXPECT_GT(force_ratio, 5.0);  // first order: 10 (medians of 60 draws)
  EXPECT_LT(force_ratio, 20.0);
  EXPECT_GT(point_ratio, 5.0);
  EXPECT_LT(point_ratio, 20.0);
  EXPECT_GT(quantile(force_err[1], 0.5), quantile(force_err[0], 0.5));
}

// The damped pseudo-inverse against its SVD form Σ σ_i/(σ_i² + λ²) u_i v_iᵀ r.
TEST(CollisionPipeline, DampedPseudoInverseMatchesItsSvdForm) {
  const LwrParameters& params = test::defaultParams();
  const Model model = buildModel(params);
  test::StateSampler rng(params, 3u);
  Data d;
  for (int n = 0; n < 50; ++n) {
    const test::RandomState s = rng.next();
    forwardKinematics(model, d, s.q);
    const int link = 1 + n % 6;
    const Vec3 p = d.oMj[link].p + Vec3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));
    const double lambda = 0.02;
    const Mat3x7 J = linkPointJacobian(d, link, p);
    const Eigen::MatrixXd Jt = J.transpose();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jt, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Vec3 expected = Vec3::Zero();
    for (int i = 0; i < 3; ++i) {
      const double sigma = svd.singularValues()[i];
      expected += sigma / (sigma * sigma + lambda * lambda) * svd.matrixV().col(i) * svd.matrixU().col(i).dot(s.x);
    }
    EXPECT_TRUE(test::nearNormwise(identifyForce(d, link, p, s.x, lambda), expected, 1e-10));
  }
}

// Not detecting, or disabled: no estimate.
TEST(CollisionPipeline, NoEstimateWithoutDetection) {
  const LwrParameters& params = test::defaultParams();
  const Model model = buildModel(params);
  Data d;
  forwardKinematics(model, d, test::sceneTestStart());
  MonitorConfig mc;
  CollisionMonitor monitor(mc);
  const Vec7 r = 0.5 * detectionThresholds(mc);  // below every threshold
  monitor.update(0.0, r);
  CollisionPipeline pipeline(PipelineConfig{}, params.capsules, 1e-3);
  EXPECT_EQ(pipeline.update(model, d, r, monitor).link, 0);
  monitor.update(0.001, 3.0 * detectionThresholds(mc));
  EXPECT_GT(pipeline.update(model, d, 3.0 * detectionThresholds(mc), monitor).link, 0);
  PipelineConfig off;
  off.enabled = false;
  CollisionPipeline disabled(off, params.capsules, 1e-3);
  EXPECT_EQ(disabled.update(model, d, 3.0 * detectionThresholds(mc), monitor).link, 0);
  EXPECT_EQ(disabled.estimate().force_N, Vec3::Zero());
  PipelineConfig bad;
  bad.force_point = "elsewhere";
  EXPECT_THROW(CollisionPipeline(bad, params.capsules, 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace lwr
