#pragma once
// Classification of a detected contact: an accidental collision or an
// intentional contact, from the frequency content of the residual r
// (docs/pipeline.md, "Classification"; Haddadin, De Luca, Albu-Schäffer,
// IEEE T-RO 2017, sec. VI). An impact makes r rise within the observer's lag
// (1/K_I = 10 ms); a deliberate push loads the arm over a large fraction of a
// second. Each tick:
//   ℓ_k = d ℓ_k−1 + (1 − d) r_k,  d = exp(−2π f_c Δt)   (first-order low-pass, exact for a step)
//   h_k = r_k − ℓ_k                                       (the part above the cut-off f_c)
//   ρ_k = Σ ‖W h‖² / Σ ‖W r‖²  over the last N = round(T_w / Δt) ticks,  W = diag(1/r_low,j)
// f_c = pipeline.class_cutoff, T_w = pipeline.class_window. While the monitor
// detects, the tick is accidental when ρ_k > pipeline.class_ratio, else
// intentional; an accidental verdict holds until detection ends (a push that
// turns into a blow is a collision from then on, never the reverse). Not
// detecting: none.
#include <vector>

#include "model/types.h"
#include "strategies/pipeline_config.h"

namespace lwr {

enum class ContactClass : int { None = 0, Accidental = 1, Intentional = 2 };

class ContactClassifier {
 public:
  // Throws std::invalid_argument naming the option for a cut-off <= 0, a
  // window shorter than one tick or a ratio outside (0, 1).
  ContactClassifier(const PipelineConfig& config, double control_period_s);
  // One tick: r and the thresholds r_low (> 0) of this tick, the monitor's detection.
  ContactClass update(const Vec7& r, const Vec7& r_low, bool detecting);
  ContactClass current() const { return class_; }
  double ratio() const { return ratio_; }  // ρ of the last update (0 before the first)

 private:
  double decay_;       // d
  double threshold_;   // pipeline.class_ratio
  std::vector<double> high_, total_;  // ‖W h‖², ‖W r‖² of the last N ticks (ring)
  std::size_t next_ = 0;
  Vec7 low_ = Vec7::Zero();  // ℓ, from r_0 = 0 (the observer's start)
  double ratio_ = 0.0;
  ContactClass class_ = ContactClass::None;
};

}  // namespace lwr
