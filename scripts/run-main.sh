#!/usr/bin/env bash
# Sets up and runs the project's main job. The paper's three experiments
# (lwr-sim) do not exist yet (issues 4-6); until they do, this runs the best
# program there is: lwr-dynamics at the paper-like "arm horizontal" pose and
# at a moving state, printing the model's M, g, C q̇, Cᵀq̇, flange pose and J.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/bin/lwr-dynamics --q 0,1.5707963267948966,0,0,0,0,0
build/bin/lwr-dynamics --q 0.2,0.7,-0.4,-1.2,0.5,0.9,-0.3 --qd 0.3,-0.5,0.8,1.1,-0.7,0.4,0.9
