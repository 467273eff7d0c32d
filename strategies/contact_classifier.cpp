#include "strategies/contact_classifier.h"

#include <cmath>
#include <stdexcept>

namespace lwr {

ContactClassifier::ContactClassifier(const PipelineConfig& config, double control_period_s)
    : decay_(std::exp(-2.0 * M_PI * config.class_cutoff * control_period_s)), threshold_(config.class_ratio) {
  if (!(config.class_cutoff > 0.0)) throw std::invalid_argument("pipeline.class_cutoff must be > 0");
  if (!(control_period_s > 0.0)) throw std::invalid_argument("control.rate must be > 0");
  const double ticks = std::round(config.class_window / control_period_s);
  if (!(ticks >= 1.0) || ticks > 1e7)
    throw std::invalid_argument("pipeline.class_window must span 1 to 1e7 control periods");
  if (!(config.class_ratio > 0.0 && config.class_ratio < 1.0))
    throw std::invalid_argument("pipeline.class_ratio must be in (0, 1)");
  high_.assign(static_cast<std::size_t>(ticks), 0.0);
  total_.assign(static_cast<std::size_t>(ticks), 0.0);
}

ContactClass ContactClassifier::update(const Vec7& r, const Vec7& r_low, bool detecting) {
  low_ = decay_ * low_ + (1.0 - decay_) * r;
  const Vec7 w = r_low.cwiseInverse();
  high_[next_] = (r - low_).cwiseProduct(w).squaredNorm();
  total_[next_] = r.cwiseProduct(w).squaredNorm();
  next_ = (next_ + 1) % high_.size();
  // Summed afresh each tick: no drift of a running sum over a long run.
  double high = 0.0, total = 0.0;
  for (std::size_t i = 0; i < high_.size(); ++i) {
    high += high_[i];
    total += total_[i];
  }
  ratio_ = total > 0.0 ? high / total : 0.0;
  if (!detecting)
    class_ = ContactClass::None;
  else if (class_ != ContactClass::Accidental)
    class_ = ratio_ > threshold_ ? ContactClass::Accidental : ContactClass::Intentional;
  return class_;
}

}  // namespace lwr
