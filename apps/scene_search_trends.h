#pragma once
// lwr-scene-search --search: the scripted search for the paper's scene,
// scored by the paper's trends (apps/scene_search_trends.cpp).
#include "experiments/scenario/scenario.h"

namespace lwr::app {

// Ranks candidate spheres (and with `poses` start poses) on top of `base`;
// prints the table and the best scene's options. Returns the exit code.
int runTrendSearch(const Scenario& base, bool quick, bool poses);

}  // namespace lwr::app
