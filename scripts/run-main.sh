#!/usr/bin/env bash
# Sets up, builds and runs the main job: lwr-sim with no arguments (the
# paper's three tests, runs test1, test2, test3) into results/paper.h5 with a
# table of the metrics, then lwr-report's figures (PNG and PDF), the summary
# CSV, test 2's animation (test2_animation.mp4 and .gif, about 140 frames) and
# the interactive viewer run.html into results/paper_figures/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p results
build/bin/lwr-sim --output results/paper.h5 "$@"
build/bin/lwr-report results/paper.h5 --out results/paper_figures --animate test2 --viewer
