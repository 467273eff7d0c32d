#!/bin/sh
# lwr-batch throughput: cases/s for a 200-case summary-only grid of the
# paper's default scene (1.1 s simulated per case) at --jobs 1 and 2 (or the
# job counts given as arguments). Not a test: timings depend on the machine.
# Usage: scripts/bench_batch.sh [BUILD_DIR] [JOBS...]
set -eu
build=${1:-build}
shift 2>/dev/null || true
jobs=${*:-1 2}
exe=$build/bin/lwr-batch
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/grid.ini" <<'GRID'
# 40 x 5 = 200 cases around the paper's obstacle
[obstacle]
stiffness = linspace(5e3, 2e4, 40)
radius = 0.03:0.005:0.05
GRID
for j in $jobs; do
  "$exe" --grid "$dir/grid.ini" --save summary --jobs "$j" --quiet -o "$dir/j$j.h5" | head -1
done
