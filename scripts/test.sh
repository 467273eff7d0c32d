#!/usr/bin/env bash
# Sets up (Debian packages, configure, build into build/) and runs the test
# suite through CTest. Extra arguments go to ctest (e.g. -R Simbody).
set -euo pipefail
cd "$(dirname "$0")/.."
LWR_BUILD_BENCHMARKS=ON scripts/setup.sh  # CI builds the benchmarks too
cd build
ctest --output-on-failure -j "$(nproc)" "$@"
