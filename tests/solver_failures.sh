#!/usr/bin/env bash
# Solver failures provoked on purpose: each must end with exit status 1, a
# message that says what failed and where, and no result file written.
#   solver_failures.sh RTG CASES_DIR
set -u
rtg=$1
cases=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # name expected-text command...
    local name=$1 want=$2
    shift 2
    "$@" --out "$tmp/out" >/dev/null 2>"$tmp/err"
    local rc=$?
    if [ "$rc" -ne 1 ]; then
        echo "FAIL $name: exit status $rc, expected 1: $(cat "$tmp/err")"; fail=$((fail + 1))
    elif ! grep -qF -- "$want" "$tmp/err"; then
        echo "FAIL $name: '$(cat "$tmp/err")' lacks '$want'"; fail=$((fail + 1))
    elif [ -e "$tmp/out" ]; then
        echo "FAIL $name: a result was written"; fail=$((fail + 1))
    else
        echo "ok   $name: $(cat "$tmp/err")"; pass=$((pass + 1))
    fi
    rm -f "$tmp/out"
}
check "CVODES too much work" "CV_TOO_MUCH_WORK" \
    "$rtg" simulate "$cases/exp6_all_motions.ini" --set sim.max_steps=20 --set sim.dt_out=10
check "CVODES at the edge of the model's domain" "edge of the model's domain at t =" \
    "$rtg" simulate "$cases/ch7.ini" --set initial.r_x=3.8 --set initial.v_r_x=5 --set sim.t_end=5
check "Ipopt iteration limit" "maximum number of iterations exceeded" \
    "$rtg" plan "$cases/ch7.ini" --set plan.max_iter=2
check "Ipopt infeasible" "infeasible" \
    "$rtg" plan "$cases/ch7.ini" --set plan.segments=2 --set move.d0=8
echo "solver_failures: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
