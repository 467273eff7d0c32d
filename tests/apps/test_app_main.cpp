// The error model of the programs (apps/app_main.h, model/input_error.h):
// bad input is exit 2, anything else (a broken invariant, I/O) exit 1.
#include <gtest/gtest.h>

#include <stdexcept>

#include "apps/app_main.h"
#include "model/input_error.h"

namespace lwr {
namespace {

template <class Error>
int exitCodeOf(const Error& error) {
  char name[] = "lwr-test";
  char* argv[] = {name, nullptr};
  return app::guarded("lwr-test", [&](int, char**) -> int { throw error; }, 1, argv);
}

TEST(AppMain, InputErrorsExitTwo) {
  EXPECT_EQ(exitCodeOf(InputError("grid.ini:3: bad")), app::kBadInput);
  EXPECT_EQ(exitCodeOf(OptionError("--obstacle.radius: -1 is out of range")), app::kBadInput);
  EXPECT_EQ(exitCodeOf(ParameterError("model.yaml: dynamics.m: missing")), app::kBadInput);
}

TEST(AppMain, EverythingElseExitsOne) {
  EXPECT_EQ(exitCodeOf(std::logic_error("broken invariant")), app::kRunFailed);
  // std::invalid_argument is a logic_error: a caller's mistake inside the
  // program (the writer's checks), not the user's input.
  EXPECT_EQ(exitCodeOf(std::invalid_argument("writeRunsToHdf5: duplicate run name")), app::kRunFailed);
  EXPECT_EQ(exitCodeOf(std::runtime_error("cannot write 'out.h5'")), app::kRunFailed);
}

TEST(AppMain, RequireThrowsLogicError) {
  EXPECT_NO_THROW(require(true, "never"));
  EXPECT_THROW(require(false, "an invariant"), std::logic_error);
  try {
    require(false, "an invariant");
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "an invariant");
    EXPECT_EQ(dynamic_cast<const InputError*>(&e), nullptr);
  }
}

}  // namespace
}  // namespace lwr
