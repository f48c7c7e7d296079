#!/usr/bin/env bash
# Bad-input cases: each tests/data/bad/*.ini names the error it must give in
# a "; expect: TEXT" line. rtg simulate must exit with status 2, print TEXT
# (file:line and what is wrong) on stderr, and write nothing under --out.
# A few --set errors are checked the same way. Usage: bad_inputs.sh RTG DIR
set -u
rtg=$1
dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { # name expected_text command...
    local name=$1 want=$2
    shift 2
    "$@" --out "$tmp/out.csv" >/dev/null 2>"$tmp/err"
    local rc=$?
    local msg
    msg=$(cat "$tmp/err")
    if [ "$rc" -ne 2 ]; then
        echo "FAIL $name: exit status $rc, expected 2 ($msg)"; fail=$((fail + 1))
    elif ! grep -qF -- "$want" "$tmp/err"; then
        echo "FAIL $name: stderr '$msg' lacks '$want'"; fail=$((fail + 1))
    elif ls "$tmp" | grep -q out.csv; then
        echo "FAIL $name: an output file was written"; fail=$((fail + 1))
    else
        echo "ok   $name: $msg"; pass=$((pass + 1))
    fi
    rm -f "$tmp"/out.csv*
}
for f in "$dir"/*.ini; do
    want=$(sed -n 's/^; expect: //p' "$f")
    check "$(basename "$f")" "$want" "$rtg" simulate "$f"
done
good="$dir/../../../cases/ch7.ini"
check "--set unknown key" "--set sim.tend: unknown key" "$rtg" simulate "$good" --set sim.tend=3
check "--set bad value" "--set crane.damping_r: must not be negative" "$rtg" simulate "$good" --set crane.damping_r=-1
check "--set malformed" "expected section.key=value" "$rtg" simulate "$good" --set damping_r=1
check "--set trolley out of range" "--set move.d0: trolley start x_T = 10 m" "$rtg" simulate "$good" --set move.d0=18
check "--set negative h_min" "--set sim.h_min: must not be negative" "$rtg" simulate "$good" --set sim.h_min=-1e-3
check "--set too many output rows" "--set sim.dt_out: 1e+26 output rows (t_end / dt_out + 1), up to 2.56e+28 bytes" \
    "$rtg" simulate "$good" --set sim.t_end=1e20 --set sim.dt_out=1e-6
check "--set too many RK4 steps" "--set sim.t_end: t_end / dt_rk4 = 1e+22 RK4 steps is more than 10^12" \
    "$rtg" simulate "$good" --set sim.method=rk4 --set sim.t_end=1e20 --set sim.dt_out=1e20
check "--set inf" "expected a finite number, got 'inf'" "$rtg" simulate "$good" --set limits.hoist_vel=inf
check "--set zero limit" "--set limits.trolley_vel: must be positive" "$rtg" simulate "$good" --set limits.trolley_vel=0
check "missing case" "cannot open" "$rtg" simulate "$dir/does_not_exist.ini"
# --set over a key the file already gives, in a section another module reads
printf '[fuzzy]\ncontrol_period = 0.01\n' > "$tmp/override.ini"
cat "$good" >> "$tmp/override.ini"
"$rtg" fuzzy "$tmp/override.ini" --set fuzzy.control_period=0.02 --json "$tmp/o.json" >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 2 ]; then
    echo "FAIL --set over a file key of [fuzzy]: $(cat "$tmp/err")"; fail=$((fail + 1))
else
    echo "ok   --set over a file key of [fuzzy]: accepted (exit $rc)"; pass=$((pass + 1))
fi
# the batch moves CSV: each bad cell named by file:line and column
moves() { # name expected_text row
    printf 'name,d0,target,cable_start,cable_end\n%s\n' "$3" > "$tmp/moves_$1.csv"
    check "batch $1" "$tmp/moves_$1.csv:2: $2" "$rtg" batch "$tmp/moves_$1.csv" "$good"
}
moves nan "d0: expected a number, got 'nan'" "a,nan,0,4,10"
moves inf "target: expected a number, got 'inf'" "a,3,inf,4,10"
moves zero_cable "cable_start: a cable length must be positive, got 0 m" "a,3,0,0,10"
moves negative_cable "cable_end: a cable length must be positive, got -10 m" "a,3,0,4,-10"
moves empty_name "empty name" ",3,0,4,10"
echo "bad_inputs: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
