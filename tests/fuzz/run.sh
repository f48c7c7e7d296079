#!/usr/bin/env bash
# Build the libFuzzer targets (clang, ASan + UBSan) and run each.
#   tests/fuzz/run.sh [SECONDS_PER_TARGET | -runs=N]   (default 60 s)
# Corpora live in tests/fuzz/corpus/<target>/ (seeded from cases/ and
# tests/data/); new interesting inputs are added there. A crash leaves its
# input as crash-* in the build folder and exits non-zero.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
limit=${1:-60}
build=${FUZZ_BUILD:-$root/build-fuzz}
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang -DRTG_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j2 --target fuzz_case fuzz_motion fuzz_fll fuzz_moves >/dev/null
case "$limit" in
    -runs=*) opt=$limit ;;
    *) opt=-max_total_time=$limit ;;
esac
status=0
for t in "$build"/tests/fuzz_*; do
    name=$(basename "$t")
    corpus="$here/corpus/${name#fuzz_}"
    mkdir -p "$corpus"
    echo "== $name ($opt)"
    work=$(mktemp -d)
    # new inputs go to a scratch folder, then only those that add coverage
    # are merged into the committed corpus (it stays small)
    (cd "$build" && "$t" "$opt" -max_len=4096 -timeout=10 -rss_limit_mb=2048 "$work" "$corpus" 2>&1 | grep -E "Done [0-9]+ runs|ERROR|SUMMARY|crash-" ) || status=1
    (cd "$build" && "$t" -merge=1 "$corpus" "$work" >/dev/null 2>&1) || true
    rm -rf "$work"
done
exit $status
