#!/usr/bin/env bash
# Sets up, builds and runs the main job: lwr-sim with no arguments, the
# paper's three tests (runs test1, test2, test3) into results/paper.h5, with a
# table of the metrics. Until the collision strategies land (issue 5) the three
# tests run the Cartesian controller only and are identical; the figures
# (lwr-report) come with the main-job issue.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p results
build/bin/lwr-sim --output results/paper.h5 "$@"
