#!/usr/bin/env bash
# Sets up (Debian packages, configure, build into build/) and runs the test
# suite through CTest. Extra arguments go to ctest (e.g. -R Simbody).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cd build
ctest --output-on-failure -j "$(nproc)" "$@"
