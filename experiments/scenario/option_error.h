#pragma once
#include "model/input_error.h"

namespace lwr {

// Bad input. The message names the option (or the INI file and line) and the
// allowed range, e.g.
//   --obstacle.stiffness: -5 is out of range; allowed: > 0 (N/m^n)
class OptionError : public InputError {
 public:
  using InputError::InputError;
};

}  // namespace lwr
