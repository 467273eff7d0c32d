#!/usr/bin/env bash
# Installs every Debian package the project needs (idempotent), then configures
# and builds into build/ (programs in build/bin/).
#   scripts/setup.sh            install + configure + build (Release)
#   SETUP_SKIP_BUILD=1 ...      install only
#   LWR_BUILD_BENCHMARKS=ON ... also build the benchmark programs (scripts/test.sh and
#                               scripts/bench.sh set it; unset: the build folder's setting, OFF at first)
set -euo pipefail
cd "$(dirname "$0")/.."

PKGS=(
  cmake g++ make
  libsimbody-dev libsundials-dev libeigen3-dev libhdf5-dev libboost-program-options-dev
  libyaml-cpp-dev liborocos-kdl-dev liburdfdom-dev libtinyxml2-dev libkdl-parser-dev libgtest-dev libbenchmark-dev pkg-config
  python3-numpy python3-h5py python3-matplotlib python3-yaml
  ffmpeg libjs-three     # lwr-report --animate (H.264 and GIF), --viewer (the build embeds three.js in its page)
  chromium-headless-shell  # tests/apps/test_lwr_report_viewer.py loads the page (skipped without it)
  pybind11-dev python3-pybind11 python3-dev python3-pytest  # python/: the module lwrcollision and its tests
  slurm-wlm munge  # tests/apps/test_slurm.py: a single-node cluster for lwr-batch --shard
)

missing=()
for p in "${PKGS[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "setup: all Debian packages present" >&2
fi

[ "${SETUP_SKIP_BUILD:-0}" = 1 ] && exit 0

JOBS=${JOBS:-$(nproc)}
cmake_args=(-DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}")
[ -n "${LWR_BUILD_BENCHMARKS:-}" ] && cmake_args+=(-DLWR_BUILD_BENCHMARKS="$LWR_BUILD_BENCHMARKS")
cmake -S . -B build "${cmake_args[@]}" >/dev/null
cmake --build build -j "$JOBS"
