#pragma once
// The reaction mode of the controller at one tick: set by the collision
// monitor and the strategies (strategies/), counted by the metrics
// (analysis/metrics.cpp) and stored, value and name, in the `mode` dataset
// (experiments/io/, docs/schema.md). It lives in model/ because that is the
// one layer all three may include: strategies/ includes only model/ and
// strategies/, and analysis/ never includes strategies/.
//
// The values are part of the file format: the `mode` dataset stores them as
// int32, and its attribute `names` holds kModeNames (names[v] = name of v).
// Renaming or renumbering one is a breaking change of the schema.
#include <array>
#include <cstddef>

namespace lwr {

enum class Mode : int { Tracking = 0, Reacting = 1, Relaxed = 2, Aborted = 3, Stopped = 4 };

inline constexpr std::array<const char*, 5> kModeNames = {"tracking", "reacting", "relaxed", "aborted", "stopped"};

// "?" for a value outside the enum.
constexpr const char* modeName(Mode mode) {
  const auto v = static_cast<std::size_t>(mode);
  return v < kModeNames.size() ? kModeNames[v] : "?";
}

}  // namespace lwr
