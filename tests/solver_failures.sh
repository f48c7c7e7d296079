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
check() { # name expected-text... -- command...
    local name=$1 want=() w
    shift
    while [ "$1" != "--" ]; do want+=("$1"); shift; done
    shift
    "$@" --out "$tmp/out" >/dev/null 2>"$tmp/err"
    local rc=$?
    if [ "$rc" -ne 1 ]; then
        echo "FAIL $name: exit status $rc, expected 1: $(cat "$tmp/err")"; fail=$((fail + 1))
    elif [ -e "$tmp/out" ]; then
        echo "FAIL $name: a result was written"; fail=$((fail + 1))
    else
        for w in "${want[@]}"; do
            if ! grep -qF -- "$w" "$tmp/err"; then
                echo "FAIL $name: '$(cat "$tmp/err")' lacks '$w'"; fail=$((fail + 1))
                rm -f "$tmp/out"
                return
            fi
        done
        echo "ok   $name: $(cat "$tmp/err")"; pass=$((pass + 1))
    fi
    rm -f "$tmp/out"
}
# CVODES: the flag, the time of the move and what to try
check "CVODES too much work" "CV_TOO_MUCH_WORK" "at t = 0.2" "raise [sim] max_steps" -- \
    "$rtg" simulate "$cases/exp6_all_motions.ini" --set sim.max_steps=20 --set sim.dt_out=10
check "CVODES at the edge of the model's domain" "edge of the model's domain at t =" "check the initial swing" -- \
    "$rtg" simulate "$cases/ch7.ini" --set initial.r_x=3.8 --set initial.v_r_x=5 --set sim.t_end=5
check "CVODES repeated error test failures" "CV_ERR_FAILURE (the error test failed repeatedly" "at t = 0 s" \
    "lower h_min" -- "$rtg" simulate "$cases/exp6_all_motions.ini" --set sim.h_min=1e-3
# Ipopt: the status, where the last iterate is stuck (the constraint, the
# segment and time of the move) and what to try
check "Ipopt iteration limit" "maximum number of iterations exceeded after 2 iterations" \
    "the largest violation at the last iterate" "in segment " "try: raise [plan] max_iter" -- \
    "$rtg" plan "$cases/ch7.ini" --set plan.max_iter=2
# (two segments cannot stop the swing; the CVODES NLP ends with Ipopt's own
# infeasibility verdict, which this checks the reporting of, without the
# retries and phase-1 check of issue 13: minutes with CVODES on 136 s
# segments; the default rk4 NLP ends with an iteration limit after its
# retries, a solver failure, which the first check covers)
check "Ipopt infeasible" "infeasible: Ipopt: the constraints look infeasible (locally)" "in segment " \
    "try: check that the [limits]" -- "$rtg" plan "$cases/ch7.ini" --set plan.segments=2 --set move.d0=8 \
    --set plan.integrator=cvodes --set plan.retries=0
# restoration demanded at the start and asked to reach full feasibility
# (required_infeasibility_reduction = 0): Ipopt's restoration phase fails
check "Ipopt restoration failure" "restoration phase failed" "the last iterate (T = " "try: another [plan] segments" -- \
    "$rtg" plan "$cases/ch7.ini" --set "plan.ipopt=start_with_resto=yes, required_infeasibility_reduction=0.0"
# Ipopt's CPU-time limit still stops the solve (the planner's fast timing
# clock, planner/ipopt_clock.c, is off when the options name it, and Ipopt
# reads getrusage from the kernel)
check "Ipopt CPU time limit" "CPU time limit exceeded" "try: raise max_cpu_time" -- \
    "$rtg" plan "$cases/ch7.ini" --set plan.retries=0 --set "plan.ipopt=max_cpu_time=1e-6"
# NLopt: no case reaches an NLopt error, so a fault-injection build hands it
# an empty box (RTG_FAIL_SOLVER=nlopt), which NLopt itself rejects
probe=$(RTG_COUNT_ALLOC=1 "$rtg" simulate "$cases/ch7.ini" --set sim.t_end=0.1 --out "$tmp/probe" 2>&1 >/dev/null)
rm -f "$tmp/probe"
if printf '%s' "$probe" | grep -q rtg-alloc-count; then
    RTG_FAIL_SOLVER=nlopt check "NLopt failure" "NLopt failed: INVALID_ARGS in the global stage" \
        "after 0 of its 40 evaluations" "try: another --seed" -- "$rtg" tune "$cases/tune_fast.ini"
else
    echo "skip NLopt failure: not a fault-injection build (the sanitizer build in .ci/run runs it)"
fi
echo "solver_failures: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
