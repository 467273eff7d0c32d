#include "strategies/strategy.h"

#include <stdexcept>

#include "strategies/none_strategy.h"
#include "strategies/nullspace_strategy.h"
#include "strategies/reflex_strategy.h"
#include "strategies/relax_strategy.h"
#include "strategies/retract_strategy.h"
#include "strategies/stop_strategy.h"

namespace lwr {

std::unique_ptr<Strategy> makeStrategy(const StrategyConfig& config, const ControlConfig& control,
                                       const CartesianInverseDynamics& controller) {
  const std::string& name = config.kind;
  const Vec7& K_V0 = control.K_V0;
  if (name == "none") return std::make_unique<NoneStrategy>(controller, config, K_V0);
  if (name == "reflex") return std::make_unique<ReflexStrategy>(controller, config, K_V0);
  if (name == "nullspace") return std::make_unique<NullspaceStrategy>(controller, config, K_V0);
  if (name == "relax") return std::make_unique<RelaxStrategy>(controller, config, K_V0);
  if (name == "stop") return std::make_unique<StopStrategy>(controller, config, K_V0);
  if (name == "retract") {
    if (!(config.retract_damping > 0.0)) throw std::invalid_argument("strategy.retract_damping must be > 0");
    return std::make_unique<RetractStrategy>(controller, config, K_V0);
  }
  throw std::invalid_argument("strategy: '" + name +
                              "' is not allowed; allowed: none, reflex, nullspace, relax, stop, retract");
}

}  // namespace lwr
