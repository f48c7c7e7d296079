#!/usr/bin/env bash
# Fault injection: walk N over every allocation of an rtg command and check
# that the Nth failing allocation ends cleanly: exit status 1 or 2, a
# message on stderr, no crash, no leak (LeakSanitizer, in the sanitizer
# build), and under the output option either no file or the complete one
# (byte for byte the file of the run without failures: rtg tune writes its
# controller before it checks it, and a failure in the check is exit 1). Needs a build with
# -DRTG_FAULT_INJECTION=ON; skips (status 77) otherwise.
#   fault_injection.sh [--first K --stride S] [--out-flag FLAG] RTG ARGS...
# The command's own output option (--out, or FLAG) is added. With --first
# and --stride only allocations 1..K and then every S-th are failed: for
# the long commands (tune, bench) whose thousands of allocations repeat the
# same few paths; the last allocation is always among them.
set -u
first=0
stride=1
outflag=--out
while :; do
    case $1 in
    --first) first=$2; shift 2 ;;
    --stride) stride=$2; shift 2 ;;
    --out-flag) outflag=$2; shift 2 ;;
    *) break ;;
    esac
done
rtg=$1
shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
total=$(RTG_COUNT_ALLOC=1 "$rtg" "$@" "$outflag" "$tmp/ok.out" 2>&1 >/dev/null | sed -n 's/^rtg-alloc-count: //p')
if [ -z "$total" ]; then
    echo "not a fault-injection build: skipped"
    exit 77
fi
pass=0
fail=0
if [ "$first" -gt 0 ]; then
    ns=$( (seq 1 "$first"; seq "$first" "$stride" "$total"; echo "$total") | awk '$1 <= '"$total"'' | sort -nu)
else
    ns=$(seq 1 "$total")
fi
for n in $ns; do
    RTG_FAIL_ALLOC=$n "$rtg" "$@" "$outflag" "$tmp/out" >/dev/null 2>"$tmp/err"
    rc=$?
    if [ "$rc" -ne 1 ] && [ "$rc" -ne 2 ]; then
        echo "FAIL allocation $n of $total: exit status $rc"; head -5 "$tmp/err"; fail=$((fail + 1))
    elif grep -q -e "LeakSanitizer" -e "AddressSanitizer" -e "runtime error" "$tmp/err"; then
        echo "FAIL allocation $n of $total: sanitizer report"; head -20 "$tmp/err"; fail=$((fail + 1))
    elif [ ! -s "$tmp/err" ]; then
        echo "FAIL allocation $n of $total: no message"; fail=$((fail + 1))
    elif [ -e "$tmp/out" ] && ! cmp -s "$tmp/out" "$tmp/ok.out"; then
        echo "FAIL allocation $n of $total: an output differing from the run without failures was written"
        fail=$((fail + 1))
    else
        pass=$((pass + 1))
    fi
    rm -f "$tmp/out" "$tmp"/out.tmp.*
done
echo "fault injection over $((pass + fail)) of the $total allocations of rtg $*: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
