#!/usr/bin/env bash
# Atomic outputs under signals: a previous result file exists; the command
# is started writing the same file and sent SIGINT (then, in a second run,
# SIGTERM) while it works. Afterwards the file must be either the previous
# one, byte for byte, or a complete new one (the same as an uninterrupted
# run writes), and no temporary file may be left beside it.
#   signal_atomic.sh DELAY_S RTG ARGS...   (--out FILE is appended)
set -u
delay=$1
shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$@" --out "$tmp/full.out" >/dev/null 2>&1 || { echo "FAIL: the uninterrupted run failed"; exit 1; }
pass=0
fail=0
for sig in INT TERM; do
    echo "previous result" > "$tmp/res.out"
    "$@" --out "$tmp/res.out" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    kill -s "$sig" "$pid" 2>/dev/null
    wait "$pid"
    rc=$?
    left=$(ls "$tmp" | grep -v -e '^res.out$' -e '^full.out$' | tr '\n' ' ')
    if [ -n "$left" ]; then
        echo "FAIL SIG$sig: left behind: $left"; fail=$((fail + 1))
    elif [ "$(cat "$tmp/res.out")" = "previous result" ]; then
        echo "ok   SIG$sig (exit $rc): the previous file is intact"; pass=$((pass + 1))
    elif cmp -s "$tmp/res.out" "$tmp/full.out"; then
        echo "ok   SIG$sig (exit $rc): the run had finished; the new file is complete"; pass=$((pass + 1))
    else
        echo "FAIL SIG$sig: the file is neither the previous nor a complete new one"; fail=$((fail + 1))
    fi
done
echo "signal_atomic: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
