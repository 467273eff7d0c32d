#include "strategies/strategy.h"

#include <stdexcept>

#include "strategies/none_strategy.h"
#include "strategies/nullspace_strategy.h"
#include "strategies/reflex_strategy.h"
#include "strategies/relax_strategy.h"
#include "strategies/stop_strategy.h"

namespace lwr {

std::unique_ptr<Strategy> makeStrategy(const std::string& name, const CartesianInverseDynamics& controller,
                                       const StrategyGains& gains) {
  if (name == "none") return std::make_unique<NoneStrategy>(controller, gains);
  if (name == "reflex") return std::make_unique<ReflexStrategy>(controller, gains);
  if (name == "nullspace") return std::make_unique<NullspaceStrategy>(controller, gains);
  if (name == "relax") return std::make_unique<RelaxStrategy>(controller, gains);
  if (name == "stop") return std::make_unique<StopStrategy>(controller, gains);
  throw std::invalid_argument("strategy: '" + name + "' is not allowed; allowed: none, reflex, nullspace, relax, stop");
}

}  // namespace lwr
