#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer into
# build-asan/ (cmake -DLWR_SANITIZE=ON) and runs the whole CTest suite under it.
# Not part of .ci/run: on two shared cores the build takes over an hour
# (docs/design.md sec. 10 gives the measured times). Extra arguments go to ctest.
#   scripts/test-sanitizers.sh                 build + every test
#   scripts/test-sanitizers.sh -R apps.lwr_sim build + the tests matching a pattern
#   JOBS=4 scripts/test-sanitizers.sh          parallel build and test jobs (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
JOBS=${JOBS:-2}

SETUP_SKIP_BUILD=1 scripts/setup.sh  # the Debian packages, nothing built

cmake_args=(-DCMAKE_BUILD_TYPE=Release -DLWR_SANITIZE=ON -DLWR_BUILD_BENCHMARKS=OFF)  # benchmarks: no tests
command -v ccache >/dev/null && cmake_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
start=$(date +%s)
cmake -S . -B build-asan "${cmake_args[@]}" >/dev/null
cmake --build build-asan -j "$JOBS"
built=$(date +%s)

# Every error stops the program with a non-zero exit, so the test that ran it fails.
# Leak checking stays on; scripts/sanitizers.supp lists the third-party leaks, each
# with its reason. The Python tests start the sanitized programs and inherit these.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:strict_init_order=1:exitcode=86"
# One exit status (86) for every sanitizer finding: distinct from the programs' 1 and 2.
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:exitcode=86"
export LSAN_OPTIONS="suppressions=$root/scripts/sanitizers.supp:print_suppressions=0"

status=0
(cd build-asan && ctest --output-on-failure -j "$JOBS" "$@") || status=$?
done_at=$(date +%s)
echo "test-sanitizers: build $((built - start)) s, tests $((done_at - built)) s, ctest exit $status" >&2
exit $status
