#!/bin/bash
# plan_block3d.sh RTG CASES_DIR: stacks laid out along both axes (issue 17).
# 1. cases/plan_block3d.ini (a laden 3D move by a block of stacks bounded in
#    X and Y, cases/block3d_stacks.csv) plans optimal; rtg simulate of its
#    replay case, checked here against the stack file: wherever the
#    container's footprint (half extents along X and Y turned by the yaw
#    theta_v + theta_s, from the container's width and length) overlaps a
#    stack in X and Y, its underside keeps stack_margin - 1 mm; and the path
#    does pass a stack's X range outside its Y range (the Y check matters).
# 2. The bay-4 stack alone (off the move's way in Y) does not touch the
#    plan (no overlap: no clearance in the JSON), while the same stack
#    spanning the whole gantry travel (X only, as before) costs >= 1 s.
# plan_block3d.sh RTG CASES_DIR STACK_FILE: check 1 over STACK_FILE instead,
# and its T against the plan over cases/block3d_stacks.csv (1e-6 relative):
# tests/data/block3d_rows.csv lists bay 1's two rows as two stacks, which
# the planner merges exactly (plan.c, merge_stacks)
set -u
RTG=$1
CASES=$2
SF=${3:-$CASES/block3d_stacks.csv}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
nice -n 5 "$RTG" plan "$CASES/plan_block3d.ini" --set "plan.stack_file=$SF" --out /dev/null --json "$T/p.json" \
    --case-out "$T/replay.ini" 2>"$T/err.txt"
rc=$?
cat "$T/err.txt"
[ $rc -eq 0 ] || { echo "FAIL: rtg plan plan_block3d.ini exit $rc"; exit 1; }
nice -n 5 "$RTG" simulate "$T/replay.ini" --set sim.dt_out=0.01 --out "$T/sim.csv" || { echo "FAIL: simulate"; exit 1; }
python3 - "$T/sim.csv" "$SF" <<'PY' || fail=1
import csv, math, sys
H, W, L, margin = 2.591, 2.438, 6.058, 0.3   # plan_block3d.ini's container and stack_margin
st = [tuple(float(v) for v in r.values()) for r in csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith('#'))]
worst, x_only = math.inf, 0
for r in csv.DictReader(open(sys.argv[1])):
    psi = float(r['theta_v']) + float(r['theta_s'])
    hx = 0.5 * W * abs(math.cos(psi)) + 0.5 * L * abs(math.sin(psi))
    hy = 0.5 * W * abs(math.sin(psi)) + 0.5 * L * abs(math.cos(psi))
    xs, ys, zs = float(r['x_s']), float(r['y_s']), float(r['z_s'])
    for (x0, x1, y0, y1, h) in st:
        if xs + hx > x0 and xs - hx < x1:
            if ys + hy > y0 and ys - hy < y1:
                worst = min(worst, zs - H - h)
            else:
                x_only += 1
print('worst clearance where the footprint overlaps a stack: %.4f m; samples over a stack in X only: %d' % (worst, x_only))
bad = 0
if not worst >= margin - 1e-3: print('FAIL: clearance below stack_margin - 1 mm'); bad = 1
if x_only == 0: print('FAIL: the path never passes a stack in X outside it in Y (the case does not test Y)'); bad = 1
sys.exit(bad)
PY
if [ $# -ge 3 ]; then
    nice -n 5 "$RTG" plan "$CASES/plan_block3d.ini" --out /dev/null --json "$T/r.json" 2>/dev/null
    python3 - "$T/p.json" "$T/r.json" <<'PY' || fail=1
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
print('over %s: %s, T = %s s (%s iterations); over block3d_stacks.csv: %s, T = %s s' % (sys.argv[1], a['status'], a['T'], a['iterations'], b['status'], b['T']))
ok = a['status'] == 'optimal' and b['status'] == 'optimal' and abs(a['T'] / b['T'] - 1) <= 1e-6
if not ok: print('FAIL: the rows listed apart do not plan as the one rectangle')
sys.exit(0 if ok else 1)
PY
    [ $fail -eq 0 ] && echo "plan_block3d: all checks passed"
    exit $fail
fi
bay4="4.381 6.819 26.971 33.029 2.591"
nice -n 5 "$RTG" plan "$CASES/plan_block3d.ini" --set plan.stack_file= --set "plan.stacks=$bay4" --out /dev/null \
    --json "$T/b4.json" 2>/dev/null || { echo "FAIL: the bay-4 stack alone"; fail=1; }
nice -n 5 "$RTG" plan "$CASES/plan_block3d.ini" --set plan.stack_file= --set "plan.stacks=4.381 6.819 2.591" --out /dev/null \
    --json "$T/x.json" 2>/dev/null
python3 - "$T/b4.json" "$T/x.json" <<'PY' || fail=1
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
print('bay-4 stack bounded in Y: T = %s s, clearance %s; the same stack along X only: %s, T = %s s' % (a['T'], a['min_stack_clearance_m'], b['status'], b['T']))
ok = a['status'] == 'optimal' and a['min_stack_clearance_m'] is None and (b['status'] != 'optimal' or b['T'] >= a['T'] + 1)
if not ok: print('FAIL: the stack off the way in Y is not ignored')
sys.exit(0 if ok else 1)
PY
[ $fail -eq 0 ] && echo "plan_block3d: all checks passed"
exit $fail
