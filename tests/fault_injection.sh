#!/usr/bin/env bash
# Fault injection: walk N over every allocation of an rtg command and check
# that the Nth failing allocation ends cleanly: exit status 1 or 2, a
# message on stderr, no crash, no leak (LeakSanitizer, in the sanitizer
# build), and no file under --out. Needs a build with
# -DRTG_FAULT_INJECTION=ON; skips (status 77) otherwise.
#   fault_injection.sh RTG ARGS...   (the command's own --out is added)
set -u
rtg=$1
shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
total=$(RTG_COUNT_ALLOC=1 "$rtg" "$@" --out "$tmp/ok.out" 2>&1 >/dev/null | sed -n 's/^rtg-alloc-count: //p')
if [ -z "$total" ]; then
    echo "not a fault-injection build: skipped"
    exit 77
fi
pass=0
fail=0
for n in $(seq 1 "$total"); do
    RTG_FAIL_ALLOC=$n "$rtg" "$@" --out "$tmp/out" >/dev/null 2>"$tmp/err"
    rc=$?
    if [ "$rc" -ne 1 ] && [ "$rc" -ne 2 ]; then
        echo "FAIL allocation $n of $total: exit status $rc"; head -5 "$tmp/err"; fail=$((fail + 1))
    elif grep -q -e "LeakSanitizer" -e "AddressSanitizer" -e "runtime error" "$tmp/err"; then
        echo "FAIL allocation $n of $total: sanitizer report"; head -20 "$tmp/err"; fail=$((fail + 1))
    elif [ ! -s "$tmp/err" ]; then
        echo "FAIL allocation $n of $total: no message"; fail=$((fail + 1))
    elif [ -e "$tmp/out" ]; then
        echo "FAIL allocation $n of $total: output written"; fail=$((fail + 1))
    else
        pass=$((pass + 1))
    fi
    rm -f "$tmp/out" "$tmp"/out.tmp.*
done
echo "fault injection over $total allocations of rtg $*: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
