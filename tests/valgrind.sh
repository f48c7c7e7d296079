#!/usr/bin/env bash
# Benchmark-sized runs of every command under valgrind memcheck (not a
# ctest: about 6 minutes). Fails on any memcheck error or definite leak.
#   tests/valgrind.sh [BUILD_DIR]     (default build)
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
rtg=${1:-$root/build}/cli/rtg
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
vg="valgrind --error-exitcode=3 --leak-check=full --errors-for-leak-kinds=definite -q"
status=0
run() {
    echo "== rtg $*"
    $vg "$rtg" "$@" >/dev/null 2>"$tmp/err"
    rc=$?
    grep -v '^rtg\|^batch:\|^bench:\|^tune' "$tmp/err" | head -20
    if [ "$rc" -eq 3 ]; then echo "memcheck errors"; status=1; else echo "exit $rc, no memcheck errors"; fi
}
run simulate "$root/cases/exp6_all_motions.ini" --out "$tmp/s.csv"
run simulate "$root/cases/adams1_trolley_gantry.ini" --set crane.model=cables --out "$tmp/c.csv"
run plan "$root/cases/ch7.ini" --out "$tmp/p.csv" --json "$tmp/p.json"
run fuzzy "$root/cases/ch7.ini" --out "$tmp/f.csv" --json "$tmp/f.json"
run geomext --theta-deg -23 --r 3 --l 10 --alpha-deg 45 --json "$tmp/g.json"
run batch "$root/tests/data/moves12.csv" "$root/cases/ch7.ini" -j 2 --out "$tmp/b.csv"
run bench --d0 4,12 --out "$tmp/bench.csv" --plot "$tmp/plots"
run tune "$root/cases/tune_fast.ini" -j 2 --out "$tmp/t.fll" --json "$tmp/t.json"
exit $status
