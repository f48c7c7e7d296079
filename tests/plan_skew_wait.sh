#!/bin/bash
# plan_skew_wait.sh RTG CASES_DIR: a start skew nothing steers (issue 17).
# ch7.ini (trolley and hoist, no gantry axis) from [initial] theta_s_deg = 1:
# rtg plan is optimal, says on stderr and in the JSON that it holds at the
# end for the damping (skew_wait_s, skew_wait_estimate_s, T_ready, note), and
# an independent run of rtg simulate on its replay case (--case-out) to
# T_ready + 10 s shows: |theta_s| > 0.1 deg just after T (the hold was
# needed), still > 0.1 deg at some time in [T_ready - 0.2 wait, T_ready]
# (a hold 20 % shorter would not do), <= 0.1 deg from T_ready on. The
# same start skew with the gantry yaw driven (plan_3d.ini) is steered: no
# hold, residual skew <= 0.1 deg.
set -u
RTG=$1
CASES=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
nice -n 5 "$RTG" plan "$CASES/ch7.ini" --set initial.theta_s_deg=1 --out /dev/null --json "$T/p.json" \
    --case-out "$T/replay.ini" 2>"$T/err.txt"
rc=$?
cat "$T/err.txt"
[ $rc -eq 0 ] || { echo "FAIL: rtg plan exit $rc"; exit 1; }
grep -q "note: .*holds at the end" "$T/err.txt" || { echo "FAIL: no note on stderr"; fail=1; }
read -r Tm wait est ready < <(python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
print(j["T"], j["skew_wait_s"], j["skew_wait_estimate_s"], j["T_ready"])
assert j["status"] == "optimal" and "holds at the end" in j["note"]
assert abs(j["T_ready"] - j["T"] - j["skew_wait_s"]) < 1e-6
assert j["residual_skew_deg"] <= 0.1 < j["skew_at_T_deg"]
' "$T/p.json") || { echo "FAIL: JSON keys"; cat "$T/p.json"; exit 1; }
echo "T = $Tm s, hold $wait s (estimate $est s), ready at $ready s"
nice -n 5 "$RTG" simulate "$T/replay.ini" --set sim.t_end="$(python3 -c "print($ready + 10)")" --out "$T/sim.csv" || {
    echo "FAIL: rtg simulate of the replay case"; exit 1; }
python3 - "$T/sim.csv" "$Tm" "$wait" "$ready" <<'PY' || fail=1
import csv, math, sys
T, w, R = (float(a) for a in sys.argv[2:5])
rows = [(float(r['t']), abs(math.degrees(float(r['theta_s'])))) for r in csv.DictReader(open(sys.argv[1]))]
def mx(a, b):
    return max(v for t, v in rows if a <= t <= b)
bad = 0
after_T, late, ready = mx(T, T + 3), mx(R - 0.2 * w, R), mx(R, R + 10)
print('max |theta_s|: %.4f deg in [T, T+3 s], %.4f in [T_ready - 0.2 wait, T_ready], %.4f after T_ready' % (after_T, late, ready))
if not after_T > 0.1: print('FAIL: no skew over tolerance after T: the hold was not needed'); bad = 1
if not late > 0.1: print('FAIL: a hold 20 % shorter would have done'); bad = 1
if not ready <= 0.1: print('FAIL: skew over 0.1 deg after T_ready'); bad = 1
sys.exit(bad)
PY
nice -n 5 "$RTG" plan "$CASES/plan_3d.ini" --set initial.theta_s_deg=1 --out /dev/null --json "$T/q.json" 2>"$T/err2.txt" || {
    echo "FAIL: plan_3d.ini with a start skew"; cat "$T/err2.txt"; fail=1; }
python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
assert "skew_wait_s" not in j and j["residual_skew_deg"] <= 0.1, j
' "$T/q.json" || { echo "FAIL: the yaw-driven move held or left skew"; fail=1; }
grep -q "note:" "$T/err2.txt" && { echo "FAIL: a note with the yaw driven"; fail=1; }
[ $fail -eq 0 ] && echo "plan_skew_wait: all checks passed"
exit $fail
