#pragma once
// The one error model of the project. Bad input (an option value, a model
// file, a grid file, a stored run that cannot be re-run) throws InputError
// or a type derived from it: the programs exit with code 2 and print its
// message, which names the option, file or line and the allowed range.
// Anything else is a failure of the program or of the machine: exit 1.
// Invariants that only a programming error can break are checked with
// require(), which throws std::logic_error (exit 1), never InputError.
#include <stdexcept>
#include <string>

namespace lwr {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws std::logic_error(message) when `condition` is false.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw std::logic_error(message);
}

}  // namespace lwr
