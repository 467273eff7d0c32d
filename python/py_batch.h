#pragma once
// lwrcollision.run_batch's grids (docs/python.md, "Batches"): a dict of options
// written as the text of a grid file (docs/batch.md), so that lwr-batch --grid
// on that text gives the same file; a list of Scenario objects as a grid of
// listed cases (Grid::fromCases).
#include <pybind11/pybind11.h>

#include <string>

#include "experiments/batch/grid.h"

namespace lwr::pyapi {

// {"strategy": ["none", "relax"], "obstacle": {"stiffness": [1e4, 2e4]}, "sample": {...}} as grid text:
// one `name = values` line per entry, in the dict's order (which is the grid's case order), full
// option names at the top, then the [grid] and [sample] sections. ValueError for a value that
// cannot be a line of the file.
std::string gridText(const pybind11::dict& grid);

// The scenarios (each validated) as the cases of a grid, in list order: named by their own names
// when these are distinct, else case-0000, ...; varied_options: the options whose values differ
// (table order); the stored text: each case's Scenario.to_ini(), commented.
Grid scenarioGrid(const pybind11::sequence& scenarios);

}  // namespace lwr::pyapi
