#!/bin/bash
# plan_reflight_clear.sh RTG CASE STACKS MAX_ITER MAX_T [--set k=v ...]: a move
# over stacks planned by rtg plan and re-flown by rtg simulate of its replay
# case at 1 ms (issue 17: the planner's own dense re-flight samples the plan
# 15-40 ms apart, and must never call a plan optimal whose footprint dips
# into a stack between its samples).
# Checks: status optimal; on the 1 ms re-flight, wherever the load's
# footprint (its half extents along X and Y turned by the yaw theta_v +
# theta_s) overlaps a stack, the underside keeps stack_margin - 1 mm; the
# planner's reported min_stack_clearance_m is no more than the 1 ms
# re-flight's + 0.5 mm (it does not overstate the clearance between its
# samples), and none (null) exactly when the 1 ms re-flight finds no overlap
# either (plan_block3d.ini passes its stacks beside them in Y); iterations <= MAX_ITER and T <= MAX_T (measured + 5%).
# STACKS: grid:FILE (a bay x row tier grid with cases/yard3d.ini's block
# keys, every loaded cell a stack), csv:FILE (x_from,x_to,y_from,y_to,height)
# or list:"x_from x_to height" (one stack over the whole gantry travel).
# LOAD="H W L" the container (height, width, length; "0 0 0": the empty
# spreader, 1.219 m half width), default the 20 ft ISO container.
set -u
RTG=$1
CASE=$2
STACKS=$3
MAXI=$4
MAXT=$5
shift 5
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
nice -n 5 "$RTG" plan "$CASE" "$@" --out /dev/null --json "$T/p.json" --case-out "$T/replay.ini" 2>"$T/err.txt"
rc=$?
cat "$T/err.txt"
[ $rc -eq 0 ] || { echo "FAIL: rtg plan $CASE $* exit $rc"; exit 1; }
nice -n 5 "$RTG" simulate "$T/replay.ini" --set sim.dt_out=0.001 --out "$T/sim.csv" || { echo "FAIL: simulate"; exit 1; }
python3 - "$T/sim.csv" "$T/p.json" "$STACKS" "$MAXI" "$MAXT" ${LOAD:-2.591 2.438 6.058} <<'PY'
import csv, json, math, sys
sim, pj, spec, maxi, maxt = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), float(sys.argv[5])
H, W, L = (float(v) for v in sys.argv[6:9])
margin = 0.3
kind, arg = spec.split(':', 1)
if kind == 'grid':
    rp, bp, tier, cw, cl = 2.85, 6.5, 2.591, 2.438, 6.058   # cases/yard3d.ini's block keys (origin 0, 0)
    grid = [[int(c) for c in l.split(',')] for l in open(arg) if l.strip() and not l.lstrip().startswith('#')]
    st = [(r * rp - cw / 2, r * rp + cw / 2, b * bp - cl / 2, b * bp + cl / 2, t * tier)
          for b, line in enumerate(grid) for r, t in enumerate(line) if t > 0]
elif kind == 'csv':
    st = [tuple(float(v) for v in r.values()) for r in csv.DictReader(l for l in open(arg) if not l.startswith('#'))]
else:
    x0, x1, h = (float(v) for v in arg.split())
    st = [(x0, x1, -math.inf, math.inf, h)]
w = max(1.219, W / 2)
worst, n = math.inf, 0
for r in csv.DictReader(open(sim)):
    psi = float(r['theta_v']) + float(r['theta_s'])
    hx = w * abs(math.cos(psi)) + 0.5 * L * abs(math.sin(psi))
    hy = w * abs(math.sin(psi)) + 0.5 * L * abs(math.cos(psi))
    xs, ys, zs = float(r['x_s']), float(r['y_s']), float(r['z_s'])
    for (x0, x1, y0, y1, h) in st:
        if xs + hx > x0 and xs - hx < x1 and ys + hy > y0 and ys - hy < y1:
            n += 1
            worst = min(worst, zs - H - h)
p = json.load(open(pj))
c = p['min_stack_clearance_m']
print('%s, T = %s s, %s iterations; planner clearance %s m, 1 ms re-flight %.4f m (%d sample-stack overlaps)'
      % (p['status'], p['T'], p['iterations'], c, worst, n))
bad = 0
if p['status'] != 'optimal': print('FAIL: not optimal'); bad = 1
if n == 0 and c is not None: print('FAIL: the planner reports an overlap the 1 ms re-flight does not find'); bad = 1
if not worst >= margin - 1e-3: print('FAIL: clearance below stack_margin - 1 mm on the 1 ms re-flight'); bad = 1
if n > 0 and (c is None or not c <= worst + 5e-4):
    print('FAIL: the planner reports more clearance than the 1 ms re-flight'); bad = 1
if not p['iterations'] <= maxi: print('FAIL: %d iterations > %d' % (p['iterations'], maxi)); bad = 1
if not p['T'] <= maxt: print('FAIL: T %s > %s' % (p['T'], maxt)); bad = 1
sys.exit(bad)
PY
