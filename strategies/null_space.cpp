#include "strategies/null_space.h"

#include <stdexcept>

namespace lwr {

NullProjector parseNullProjector(const std::string& name) {
  if (name == "dynamic") return NullProjector::Dynamic;
  if (name == "pinv") return NullProjector::PseudoInverse;
  throw std::invalid_argument("strategy.null_projector: '" + name + "' is not allowed; allowed: dynamic, pinv");
}

}  // namespace lwr
