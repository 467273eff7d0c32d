#!/bin/sh
# lwr-batch throughput and output cost (docs/performance.md, "Batches"). Not a
# test: timings depend on the machine. Runs each named batch once and prints a
# table with the wall time, the writer's HDF5 and journal time (what
# lwr-batch reports as "output"), its cost per case and share of the wall
# time, the work after the last case finished, and the peak resident memory
# (/usr/bin/time -v, when installed).
#
# Usage: scripts/bench_batch.sh [BUILD_DIR] [BATCH...]
#   BATCH: short400 short4000 (50 ms motions without obstacle, --save summary),
#          paper200 (200 cases of the paper's scene, --save summary),
#          paper10000 (10,000 cases of the paper's scene, --save summary: the
#          memory and after-last-case targets; about 20 min on 2 idle cores),
#          rotor (--study rotor: 12 cases with time series),
#          series25 (25 cases of the paper's scene with time series),
#          merge8x1250 (8 shards x 1,250 cases of 2 ms motions, --save summary, then
#          lwr-batch merge: its wall and CPU time and peak memory, in a second table);
#          default: all but merge8x1250. JOBS (default 2) sets --jobs; JOBS="1 2" runs each twice.
set -eu
build=${1:-build}
shift 2>/dev/null || true
batches=${*:-short400 short4000 paper200 rotor series25}
case " $batches " in *" merge8x1250 "*) merge=1 ;; *) merge=0 ;; esac
batches=$(echo " $batches " | sed 's/ merge8x1250 / /g')
jobs_list=${JOBS:-2}
exe=$build/bin/lwr-batch
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

# Short cases: 50 ms of motion over 2 cm, no rest, no obstacle: the run costs
# a few ms, so the batch measures the writer.
short_grid() {
  cat <<GRID
[trajectory]
duration = 0.05
rest_before = 0
rest_after = 0
length = 0.02
[obstacle]
enabled = false
stiffness = linspace(1e3, 2e4, $1)
GRID
}

write_grid() {  # NAME -> $dir/NAME.ini, and the lwr-batch arguments in $args
  case $1 in
    short400) short_grid 400 > "$dir/$1.ini"; args="--grid $dir/$1.ini --save summary" ;;
    short4000) short_grid 4000 > "$dir/$1.ini"; args="--grid $dir/$1.ini --save summary" ;;
    paper200)
      printf '%s\n' '# 40 x 5 = 200 cases around the paper'"'"'s obstacle' '[obstacle]' \
        'stiffness = linspace(5e3, 2e4, 40)' 'radius = 0.03:0.005:0.05' > "$dir/$1.ini"
      args="--grid $dir/$1.ini --save summary" ;;
    paper10000)
      printf '%s\n' '# 100 x 100 = 10,000 cases around the paper'"'"'s obstacle' '[obstacle]' \
        'stiffness = linspace(5e3, 2e4, 100)' 'radius = linspace(0.03, 0.05, 100)' > "$dir/$1.ini"
      args="--grid $dir/$1.ini --save summary" ;;
    rotor) args="--study rotor" ;;
    series25)
      printf '%s\n' '[obstacle]' 'stiffness = linspace(5e3, 2e4, 5)' 'radius = 0.03:0.005:0.05' > "$dir/$1.ini"
      args="--grid $dir/$1.ini --save series" ;;
    *) echo "bench_batch.sh: unknown batch '$1' (short400 short4000 paper200 paper10000 rotor series25 merge8x1250)" >&2
       exit 2 ;;
  esac
}

# One line of lwr-batch's report -> "cases wall output share after" (after: "-" when not reported).
parse() {
  sed -n 's/^\([0-9]*\) cases: .*; \([0-9.]*\) s with [0-9]* jobs.*output \([0-9.]*\) s (\([0-9.]*\) %.*/\1 \2 \3 \4/p;
          s/^\([0-9]*\) cases: .*; \([0-9.]*\) s with [0-9]* jobs.*HDF5 writing and assembly \([0-9.]*\) s (\([0-9.]*\) %.*/\1 \2 \3 \4/p' "$1" | head -1
}

[ -n "$(echo $batches)" ] && printf '| batch | jobs | cases | wall s | output s | output ms/case | output share | output CPU ms/case | after last case s | max RSS MB |\n'
[ -n "$(echo $batches)" ] && printf '|---|---|---|---|---|---|---|---|---|---|\n'
for b in $batches; do
  write_grid "$b"
  for j in $jobs_list; do
    out="$dir/$b-j$j.h5"
    rm -rf "$out" "$out.parts"
    if [ -x /usr/bin/time ]; then
      # shellcheck disable=SC2086
      /usr/bin/time -v -o "$dir/time.txt" "$exe" $args --jobs "$j" --quiet --keep-parts -o "$out" > "$dir/report.txt" || true
      rss=$(sed -n 's/.*Maximum resident set size (kbytes): \([0-9]*\)/\1/p' "$dir/time.txt")
      rss=$(awk -v k="$rss" 'BEGIN { printf "%.0f", k / 1024 }')
    else
      # shellcheck disable=SC2086
      "$exe" $args --jobs "$j" --quiet --keep-parts -o "$out" > "$dir/report.txt" || true
      rss=-
    fi
    line=$(parse "$dir/report.txt")
    if [ -z "$line" ]; then
      echo "bench_batch.sh: $b: no report from lwr-batch:" >&2
      cat "$dir/report.txt" >&2
      exit 1
    fi
    cpu=$(sed -n 's/.*; CPU \([0-9.]*\) s;.*/\1/p' "$dir/report.txt" | head -1)
    after=$(sed -n 's/.*after the last case \([0-9.]*\) s.*/\1/p' "$dir/report.txt" | head -1)
    if [ -z "$after" ] && ls "$out.parts"/case-*.h5 > /dev/null 2>&1; then
      # A writer that does not report it (one part file per case): from the
      # newest part's modification time to the output's.
      last=$(stat -c %.9Y "$out.parts"/case-*.h5 | sort -n | tail -1)
      after=$(awk -v a="$last" -v b="$(stat -c %.9Y "$out")" 'BEGIN { printf "%.2f", b - a }')
    fi
    # shellcheck disable=SC2086
    set -- $line
    awk -v b="$b" -v j="$j" -v n="$1" -v w="$2" -v o="$3" -v s="$4" -v c="${cpu:-}" -v a="${after:--}" -v r="$rss" \
      'BEGIN { cm = c == "" ? "-" : sprintf("%.3f", 1000 * c / n)
               printf "| %s | %s | %s | %.2f | %.3f | %.3f | %.1f %% | %s | %s | %s |\n", b, j, n, w, o, 1000 * o / n, s, cm, a, r }'
    rm -rf "$out" "$out.parts"
  done
done

# lwr-batch merge of 8 shards x 1,250 summary cases (2 ms motions: the shards
# are cheap to make, and a summary case's file content does not depend on its
# motion's length).
[ "$merge" = 1 ] || exit 0
short_grid 10000 | sed 's/^duration = 0.05/duration = 0.002/; s/^length = 0.02/length = 0.001/' > "$dir/merge.ini"
printf '\n| merge | shards | cases | shard files MB | merge wall s | merge CPU s | max RSS MB |\n|---|---|---|---|---|---|---|\n'
for j in $jobs_list; do
  for k in 0 1 2 3 4 5 6 7; do
    "$exe" --grid "$dir/merge.ini" --save summary --shard "$k/8" --jobs "$j" --quiet -o "$dir/shard_$k.h5" > /dev/null || true
  done
  mb=$(du -cm "$dir"/shard_?.h5 | tail -1 | cut -f1)
  rm -f "$dir/merged.h5"
  if [ -x /usr/bin/time ]; then
    /usr/bin/time -v -o "$dir/time.txt" "$exe" merge "$dir/merged.h5" "$dir"/shard_?.h5 > /dev/null || true
    wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): \(.*\)/\1/p' "$dir/time.txt" |
      awk -F: '{ s = 0; for (i = 1; i <= NF; ++i) s = 60 * s + $i; printf "%.2f", s }')
    cpu=$(awk -F': ' '/User time|System time/ { s += $2 } END { printf "%.2f", s }' "$dir/time.txt")
    rss=$(sed -n 's/.*Maximum resident set size (kbytes): \([0-9]*\)/\1/p' "$dir/time.txt" |
      awk '{ printf "%.0f", $1 / 1024 }')
  else
    start=$(date +%s.%N)
    "$exe" merge "$dir/merged.h5" "$dir"/shard_?.h5 > /dev/null || true
    wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
    cpu=- rss=-
  fi
  [ -f "$dir/merged.h5" ] || { echo "bench_batch.sh: lwr-batch merge wrote no file" >&2; exit 1; }
  printf '| merge8x1250 | 8 | 10000 | %s | %s | %s | %s |\n' "$mb" "$wall" "$cpu" "$rss"
  rm -f "$dir"/shard_?.h5 "$dir/merged.h5"
done
