#!/usr/bin/env bash
# Simulation speed and batch memory of issue 13 (a benchmark, not a test).
#   bash tests/bench_sim.sh [BUILD_DIR] [MOVES] [RUNS]     (from the source tree)
# 1. build/tests/bench_sim RUNS: experiment 6, CVODES (before) vs erk (new),
#    and the closed-loop flights of the ch. 7 move (thesis and tracking).
# 2. rtg batch memory: MOVES (default 10000) moves of cases/yard/gen_yard.py
#    (seed 13) without stacks (the first MOVES rows whose stacks column is
#    empty; moves over stacks plan 10-50x slower and weigh no more), planned
#    with plan.segments = 10 to keep the run short (the memory per move does
#    not depend on N), -j 2. Printed: the largest resident set of any one
#    process (/usr/bin/time: the parent or a worker) and the peak of the
#    summed resident sets of the parent and its workers sampled every 0.1 s
#    (an upper bound of the batch's memory: pages shared after fork count
#    once per process), and the wall time.
set -euo pipefail
build=${1:-build}
moves=${2:-10000}
runs=${3:-21}
"$build/tests/bench_sim" "$runs"
echo
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 cases/yard/gen_yard.py $((moves * 2)) 13 | awk -F, -v n="$moves" 'NR == 1 || ($6 == "" && c++ < n)' \
    > "$tmp/moves.csv"
/usr/bin/time -v -o "$tmp/time.txt" "$build/cli/rtg" batch "$tmp/moves.csv" cases/yard/yard.ini \
    --set plan.segments=10 -j 2 --out "$tmp/summary.csv" 2> "$tmp/err.txt" &
tpid=$!
peak=0
while kill -0 "$tpid" 2> /dev/null; do
    # the rtg parent is time's child; its workers are the parent's children
    sum=0
    for p in $(pgrep -P "$tpid" 2> /dev/null) $(for q in $(pgrep -P "$tpid" 2> /dev/null); do pgrep -P "$q"; done); do
        r=$(awk '/^VmRSS:/ {print $2}' "/proc/$p/status" 2> /dev/null || true)
        sum=$((sum + ${r:-0}))
    done
    [ "$sum" -gt "$peak" ] && peak=$sum
    sleep 0.1
done
wait "$tpid" || true
rows=$(($(wc -l < "$tmp/summary.csv") - 1))
opt=$(grep -c ',optimal,' "$tmp/summary.csv" || true)
maxrss=$(awk -F: '/Maximum resident/ {gsub(/ /, "", $2); print $2}' "$tmp/time.txt")
wall=$(awk '/Elapsed \(wall clock\)/ {print $NF}' "$tmp/time.txt")
printf 'rtg batch, %d moves without stacks (gen_yard.py seed 13), plan.segments = 10, -j 2: %d rows, %d optimal, %s wall\n' \
    "$moves" "$rows" "$opt" "$wall"
printf '  largest resident set of one process: %.1f MB; peak summed resident sets (parent + workers): %.1f MB\n' \
    "$(echo "$maxrss / 1024" | bc -l)" "$(echo "$peak / 1024" | bc -l)"
