#!/bin/bash
# plan_jerk_gantry.sh RTG CASES_DIR: jerk limits on the gantry axes (issue 17,
# [plan] jerk_gantry for X and Y, jerk_yaw_deg for the yaw, as jerk_trolley
# and jerk_hoist). cases/plan_3d.ini with gantry X travel too: the replay
# case's [inputs] (the plan's acceleration staircase, read here) keep every
# step of a gantry axis within J tau and its first and last value within
# J tau / 2 (the drive rests at both ends), and the plan is not faster than
# the same move without the limits (here the gantry Y's limit binds and
# costs time: the case tests it).
set -u
RTG=$1
CASES=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
J=0.05
JY=0.3
"$RTG" plan "$CASES/plan_3d.ini" --set move.gantry_d0=3 --out /dev/null --json "$T/free.json" 2>/dev/null ||
    { echo "FAIL: the move without jerk limits"; exit 1; }
"$RTG" plan "$CASES/plan_3d.ini" --set move.gantry_d0=3 --set plan.jerk_gantry=$J --set plan.jerk_yaw_deg=$JY \
    --out /dev/null --json "$T/jerk.json" --case-out "$T/replay.ini" 2>"$T/err" || { cat "$T/err"; echo "FAIL: rtg plan with gantry jerk limits"; exit 1; }
cat "$T/err"
python3 - "$T/replay.ini" "$T/free.json" "$T/jerk.json" $J $JY <<'PY'
import json, sys
J, JY = float(sys.argv[4]), float(sys.argv[5])
inputs, sec = {}, None
for l in open(sys.argv[1]):
    l = l.strip()
    if l.startswith('['): sec = l
    elif sec == '[inputs]' and '=' in l:
        k, v = (x.strip() for x in l.split('=', 1))
        inputs[k] = [tuple(float(w) for w in p.split(' for ')) for p in v.split(',')]
bad, binds = 0, 0.0
for key, lim in (('x_v', J), ('y_v', J), ('theta_v_deg', JY)):
    prof = inputs.get(key)
    if not prof:
        print('FAIL: the replay has no %s profile' % key); bad = 1; continue
    tau = prof[0][1]
    u = [a for a, _ in prof]
    steps = [abs(u[0]), abs(u[-1])]
    worst = max(max(abs(u[k] - u[k - 1]) / (lim * tau) for k in range(1, len(u))), 2 * max(steps) / (lim * tau))
    print('%s: %d segments of %.4f s, largest step / (J tau) %.6f, peak acceleration %.4g' % (key, len(u), tau, worst, max(map(abs, u))))
    if worst > 1 + 1e-6: print('FAIL: %s exceeds its jerk limit' % key); bad = 1
    binds = max(binds, worst)
a, b = (json.load(open(f)) for f in sys.argv[2:4])
print('T without the gantry jerk limits %.6f s, with %.6f s' % (a['T'], b['T']))
if not b['T'] >= a['T'] * (1 - 1e-5): print('FAIL: faster with jerk limits'); bad = 1
if not (binds > 0.999 and b['T'] > 1.01 * a['T']): print('FAIL: no gantry jerk limit binds (the case does not test them)'); bad = 1
sys.exit(bad)
PY
