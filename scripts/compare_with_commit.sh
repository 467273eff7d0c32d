#!/usr/bin/env bash
# Behaviour check of a refactor: builds an earlier commit in a temporary folder, runs it and this
# tree's programs on the same inputs, and compares the HDF5 files with scripts/compare_h5.py
# (everything of the old file must be in the new one, bit for bit; provenance and /timing aside;
# additions are listed).
#
#   scripts/compare_with_commit.sh [options] COMMIT [WHAT...]
#
# WHAT: "sim" (lwr-sim with no arguments: the paper's three tests) and study names (lwr-batch
# --study NAME). Default: sim and every built-in study the OLD program knows (read from its
# "--study" error message: today thresholds, rotor, detection, integrators).
# Options:
#   --only A,B        same as WHAT (e.g. --only sim,rotor): a subset, since the studies take
#                     minutes on 2 cores
#   --jobs N          lwr-batch --jobs (default 2)
#   --build-jobs N    parallel compile jobs for both builds (default 2)
#   --new-build DIR   this tree's build folder (default build/; configured (Release) if it is
#                     not yet, its settings kept if it is; the programs are rebuilt unless
#                     --no-build-new)
#   --no-build-new    use DIR/bin/lwr-sim and lwr-batch as they are
#   --keep DIR        copy the old/ and new/ output files to DIR
#   --ignore GLOB     passed to compare_h5.py (repeatable), e.g. --ignore '/@grid_file'
# Prints the wall time of each build and of each program run, one PASS/FAIL line per file with
# its differences and additions, and exits 0 only if every file passes (1 otherwise, 2 bad usage).
# Compilation goes through ccache when it is installed (CCACHE_DIR as set by the caller); the
# old tree is built with CCACHE_BASEDIR set to the temporary folder, so that building the same
# commit again hits the cache. Example:
#   scripts/compare_with_commit.sh 5f57c11 --only sim,rotor
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }

commit="" ; whats=() ; jobs=2 ; build_jobs=2 ; new_build="$here/build" ; build_new=1 ; keep="" ; ignores=()
while [ $# -gt 0 ]; do
  case "$1" in
    --only) IFS=, read -ra more <<<"${2:?--only needs a list}"; whats+=("${more[@]}"); shift 2 ;;
    --jobs) jobs=${2:?}; shift 2 ;;
    --build-jobs) build_jobs=${2:?}; shift 2 ;;
    --new-build) new_build=$(realpath -m "${2:?}"); shift 2 ;;
    --no-build-new) build_new=0; shift ;;
    --keep) keep=$(realpath -m "${2:?}"); shift 2 ;;
    --ignore) ignores+=(--ignore "${2:?}"); shift 2 ;;
    -h|--help) usage ;;
    -*) echo "compare_with_commit: unknown option $1" >&2; usage ;;
    *) if [ -z "$commit" ]; then commit=$1; else whats+=("$1"); fi; shift ;;
  esac
done
[ -n "$commit" ] || usage
sha=$(git -C "$here" rev-parse --verify --quiet "$commit^{commit}") ||
  { echo "compare_with_commit: '$commit' is not a commit of $here" >&2; exit 2; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/lwr-compare.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
trap 'exit 130' INT TERM

now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

# build SRC BUILD NAME: configures BUILD (Release) unless it is configured already (this tree's
# build/ keeps its settings), builds the two programs; the log goes to BUILD/compare_with_commit.log.
build() {
  local t0; t0=$(now)
  mkdir -p "$2"
  local configure=(cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}")
  [ -f "$2/CMakeCache.txt" ] && configure=(true)
  if ! { "${configure[@]}" &&
         cmake --build "$2" -j "$build_jobs" --target lwr-sim lwr-batch; } >"$2/compare_with_commit.log" 2>&1; then
    tail -30 "$2/compare_with_commit.log" >&2
    echo "compare_with_commit: building $1 failed (log above)" >&2
    exit 1
  fi
  local type; type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$2/CMakeCache.txt")
  echo "build $3: $(secs "$t0") s ($type)"
  [ "$type" = Release ] || echo "compare_with_commit: note: $2 is a $type build, the old one Release" >&2
}

echo "old: $commit = $sha; new: $here (build $new_build)"
mkdir -p "$tmp/src"
git -C "$here" archive "$sha" | tar -x -C "$tmp/src"
CCACHE_BASEDIR="$tmp" build "$tmp/src" "$tmp/build" old
old_bin="$tmp/build/bin"
if [ "$build_new" = 1 ]; then
  mkdir -p "$new_build"
  build "$here" "$new_build" new
fi
new_bin="$new_build/bin"
for p in "$new_bin/lwr-sim" "$new_bin/lwr-batch"; do
  [ -x "$p" ] || { echo "compare_with_commit: $p is missing" >&2; exit 2; }
done

# The old program names its studies in the message for an unknown one ("...; allowed: a, b, c").
if [ ${#whats[@]} -eq 0 ]; then
  studies=$("$old_bin/lwr-batch" --study '?' 2>&1 | sed -n 's/.*allowed: //p' | tr -d ',' || true)
  [ -n "$studies" ] || { echo "compare_with_commit: the old lwr-batch lists no studies" >&2; exit 1; }
  read -ra whats <<<"sim $studies"
fi

# run SIDE WHAT: runs the program of SIDE (old/new) in $tmp/SIDE; prints its time and exit code.
run() {
  local bin=$old_bin; [ "$1" = new ] && bin=$new_bin
  local t0 rc=0; t0=$(now)
  mkdir -p "$tmp/$1"
  if [ "$2" = sim ]; then
    (cd "$tmp/$1" && "$bin/lwr-sim" -o sim.h5 >sim.out 2>&1) || rc=$?
  else
    (cd "$tmp/$1" && "$bin/lwr-batch" --study "$2" --jobs "$jobs" -q -o "study-$2.h5" \
       >"study-$2.out" 2>&1) || rc=$?
  fi
  echo "$(secs "$t0") s, exit $rc"
}

all_ok=1
for what in "${whats[@]}"; do
  file=sim.h5; [ "$what" = sim ] || file="study-$what.h5"
  t_old=$(run old "$what"); t_new=$(run new "$what")
  echo "run $what: old $t_old; new $t_new"
  if [ "${t_old#*exit }" != "${t_new#*exit }" ]; then
    echo "FAIL $file: exit codes differ (old ${t_old#*exit }, new ${t_new#*exit })"
    tail -5 "$tmp/new/${file%.h5}.out" | sed 's/^/  new: /'
    all_ok=0
    continue
  fi
  /usr/bin/python3 "$here/scripts/compare_h5.py" "$tmp/old/$file" "$tmp/new/$file" --label "$file" \
    "${ignores[@]}" || all_ok=0
done

if [ -n "$keep" ]; then
  mkdir -p "$keep" && cp -r "$tmp/old" "$tmp/new" "$keep/" && echo "outputs kept in $keep/{old,new}"
fi
if [ "$all_ok" = 1 ]; then echo "compare_with_commit: all PASS"; else echo "compare_with_commit: FAIL"; fi
[ "$all_ok" = 1 ]
