// The classification of strategies/contact_classifier.h against closed forms:
// for a step of r (an impact seen through the observer is faster still) the
// low-pass is ℓ_k = A (1 − d^(k−k0+1)), so h_k = A d^(k−k0+1) and the window's
// ratio is a geometric sum; a slow ramp is intentional; an accidental verdict
// holds while detecting and resets when detection ends.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "strategies/contact_classifier.h"

namespace lwr {
namespace {

constexpr double kDt = 1e-3;
const Vec7 kRLow = (Vec7() << 2, 2, 1, 1, 1, 0.4, 0.4).finished();

TEST(ContactClassifier, StepRatioIsTheGeometricSum) {
  PipelineConfig config;  // class_cutoff 3 Hz, class_window 0.05 s, class_ratio 0.25
  ContactClassifier c(config, kDt);
  const double d = std::exp(-2.0 * M_PI * config.class_cutoff * kDt);
  const auto N = static_cast<int>(std::lround(config.class_window / kDt));
  const Vec7 A = (Vec7() << 0, 3, 0, 2, 0, 0, 0).finished();  // a step on joints 2 and 4
  for (int k = 0; k < 10; ++k) c.update(Vec7::Zero(), kRLow, false);
  for (int m = 1; m <= 3 * N; ++m) {
    c.update(A, kRLow, m > 1);
    // Ticks 1..m of the step in the window (at most N): Σ d^(2i) over those, against their count.
    const int in = std::min(m, N);
    double high = 0.0;
    for (int i = m - in + 1; i <= m; ++i) high += std::pow(d, 2 * i);
    EXPECT_NEAR(c.ratio(), high / in, 1e-12) << m;
  }
  EXPECT_EQ(c.current(), ContactClass::Accidental);  // latched: the ratio is below 0.25 by now
  EXPECT_LT(c.ratio(), config.class_ratio);
  EXPECT_EQ(c.update(A, kRLow, false), ContactClass::None);      // detection ended
  EXPECT_EQ(c.update(A, kRLow, true), ContactClass::Intentional);  // a new episode, judged afresh
}

TEST(ContactClassifier, SlowRampIsIntentionalAndTurnsAccidentalAtABlow) {
  PipelineConfig config;
  ContactClassifier c(config, kDt);
  Vec7 r = Vec7::Zero();
  ContactClass cls = ContactClass::None;
  for (int k = 0; k < 1000; ++k) {  // 4 N*m/s on joint 4 for 1 s: the threshold 1 N*m at 0.25 s
    r[3] = 4.0 * k * kDt;
    cls = c.update(r, kRLow, std::abs(r[3]) > kRLow[3]);
    if (std::abs(r[3]) > kRLow[3]) ASSERT_EQ(cls, ContactClass::Intentional) << k;
  }
  // The ramp's part above f_c settles at the filter's lag, h = a Δt d/(1 − d)
  // (a τ_c in continuous time, τ_c = 1/(2π f_c)): ρ = h² / mean r² over the window ≪ 0.25.
  const double d = std::exp(-2.0 * M_PI * config.class_cutoff * kDt), h = 4.0 * kDt * d / (1.0 - d);
  double mean_r2 = 0.0;
  for (int k = 950; k < 1000; ++k) mean_r2 += std::pow(4.0 * k * kDt, 2) / 50.0;
  EXPECT_NEAR(c.ratio(), h * h / mean_r2, 1e-9);
  r[3] += 40.0;  // a blow on top of the push, its energy well above the push's in the window
  EXPECT_EQ(c.update(r, kRLow, true), ContactClass::Accidental);
  r[3] -= 40.0;
  EXPECT_EQ(c.update(r, kRLow, true), ContactClass::Accidental);  // holds while detecting
}

TEST(ContactClassifier, RefusesBadSettings) {
  PipelineConfig bad;
  bad.class_cutoff = 0.0;
  EXPECT_THROW(ContactClassifier(bad, kDt), std::invalid_argument);
  bad = PipelineConfig{};
  bad.class_window = 0.4 * kDt;  // shorter than one tick
  EXPECT_THROW(ContactClassifier(bad, kDt), std::invalid_argument);
  bad = PipelineConfig{};
  bad.class_ratio = 1.0;
  EXPECT_THROW(ContactClassifier(bad, kDt), std::invalid_argument);
}

}  // namespace
}  // namespace lwr
