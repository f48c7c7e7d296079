#!/usr/bin/env bash
# Atomic outputs under signals: a previous result file exists; the command
# is started writing the same file and sent SIGINT (then, in a second run,
# SIGTERM) while it works. Afterwards the file must be either the previous
# one, byte for byte, or a complete new one (as many lines as an
# uninterrupted run writes, the same header, ending in a newline: timings
# inside differ from run to run), and no temporary file may be left beside it.
# With --link the output is a symbolic link to the result file: the link
# must stay a link and its target obey the same rule (issue 15).
#   signal_atomic.sh [--link] DELAY_S RTG ARGS...   (--out FILE is appended)
set -u
link=0
if [ "$1" = --link ]; then
    link=1
    shift
fi
delay=$1
shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# the uninterrupted run: exit 0, or 1 for a result written that misses its
# goal (rtg tune writes its controller all the same)
"$@" --out "$tmp/full.out" >/dev/null 2>&1
rc=$?
if [ "$rc" -gt 1 ] || [ ! -s "$tmp/full.out" ]; then
    echo "FAIL: the uninterrupted run failed (exit $rc)"
    exit 1
fi
pass=0
fail=0
for sig in INT TERM; do
    echo "previous result" > "$tmp/res.out"
    out="$tmp/res.out"
    if [ "$link" -eq 1 ]; then
        rm -f "$tmp/link.out"
        ln -s res.out "$tmp/link.out"
        out="$tmp/link.out"
    fi
    "$@" --out "$out" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    kill -s "$sig" "$pid" 2>/dev/null
    wait "$pid"
    rc=$?
    left=$(ls "$tmp" | grep -v -e '^res.out$' -e '^full.out$' -e '^link.out$' | tr '\n' ' ')
    if [ "$link" -eq 1 ] && [ ! -L "$tmp/link.out" ]; then
        echo "FAIL SIG$sig: the symbolic link was replaced"; fail=$((fail + 1))
    elif [ -n "$left" ]; then
        echo "FAIL SIG$sig: left behind: $left"; fail=$((fail + 1))
    elif [ "$(cat "$tmp/res.out")" = "previous result" ]; then
        echo "ok   SIG$sig (exit $rc): the previous file is intact"; pass=$((pass + 1))
    elif [ "$(wc -l < "$tmp/res.out")" = "$(wc -l < "$tmp/full.out")" ] &&
         [ "$(head -1 "$tmp/res.out")" = "$(head -1 "$tmp/full.out")" ] &&
         [ -z "$(tail -c 1 "$tmp/res.out")" ]; then
        echo "ok   SIG$sig (exit $rc): the new file is complete (the run had finished, or wrote its best so far)"; pass=$((pass + 1))
    else
        echo "FAIL SIG$sig: the file is neither the previous nor a complete new one"; fail=$((fail + 1))
    fi
done
echo "signal_atomic: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
