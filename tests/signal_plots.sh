#!/usr/bin/env bash
# rtg bench --plot DIR under signals: a complete run fills DIR; then runs
# into the same DIR are sent SIGINT / SIGTERM at several points of their
# run (spread over the measured length of an uninterrupted one, the last
# ones late, while the plots are drawn). Afterwards DIR must hold every
# plot file, each PNG complete (it ends with the IEND chunk), and no
# temporary folder may be left in it.
#   signal_plots.sh RTG ARGS...   (--plot DIR is appended)
set -u
command -v gnuplot >/dev/null 2>&1 || { echo "gnuplot is not installed: skipped"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dir=$tmp/plots
t0=$(date +%s.%N)
"$@" --plot "$dir" >/dev/null 2>&1 || { echo "FAIL: the uninterrupted run failed"; exit 1; }
t1=$(date +%s.%N)
files=$(ls "$dir" | sort)
nfiles=$(echo "$files" | wc -l)
[ "$nfiles" -ge 14 ] || { echo "FAIL: the uninterrupted run drew $nfiles files, expected 14"; exit 1; }
pass=0
fail=0
for frac in 0.5 0.8 0.9 0.95 0.98; do
    for sig in INT TERM; do
        delay=$(awk -v a="$t0" -v b="$t1" -v f="$frac" 'BEGIN { printf "%.3f", (b - a) * f }')
        "$@" --plot "$dir" >/dev/null 2>&1 &
        pid=$!
        sleep "$delay"
        kill -s "$sig" "$pid" 2>/dev/null
        wait "$pid"
        rc=$?
        bad=""
        left=$(ls -A "$dir" | grep '^\.rtg-plot' | tr '\n' ' ')
        [ -n "$left" ] && bad="left behind: $left"
        [ "$(ls "$dir" | sort)" = "$files" ] || bad="$bad; the file set changed"
        for png in "$dir"/*.png; do
            [ "$(tail -c 8 "$png" | head -c 4)" = "IEND" ] || bad="$bad; $(basename "$png") is truncated"
        done
        if [ -n "$bad" ]; then
            echo "FAIL SIG$sig at ${delay}s: $bad"; fail=$((fail + 1))
        else
            echo "ok   SIG$sig at ${delay}s (exit $rc): every plot file complete, nothing left behind"; pass=$((pass + 1))
        fi
    done
done
echo "signal_plots: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
