#!/bin/bash
# plan_csv_gantry.sh RTG CASES_DIR: rtg plan's trajectory CSV carries the
# gantry's rates and accelerations (issue 17: v_x_v,a_x_v,v_y_v,a_y_v,
# v_theta_v,a_theta_v after the planar columns). On cases/plan_3d.ini (gantry
# Y and yaw driven, gantry X still): each rate integrates (trapezoid, exact
# for the piecewise-linear rate of a piecewise-constant acceleration) to its
# position's change, each acceleration (the value from a row to the next)
# to its rate's change, within the printed digits (9, t to 1e-6 s); every rate and
# acceleration within its [limits]; the still gantry X all zero; the planar
# columns as they were (the first 16 of the header).
set -u
RTG=$1
CASES=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$RTG" plan "$CASES/plan_3d.ini" --out "$T/p.csv" 2>/dev/null || { echo "FAIL: rtg plan plan_3d.ini"; exit 1; }
python3 - "$T/p.csv" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
head = list(rows[0].keys())
bad = 0
if head[:16] != 't,x_v,y_v,theta_v,x_T,l,r_x,r_y,theta_s,x_s,y_s,z_s,v_x_T,a_x_T,v_l,a_l'.split(','):
    print('FAIL: the planar columns changed: %s' % head[:16]); bad = 1
lim = {'x_v': (0.25, 2.23), 'y_v': (0.25, 2.23), 'theta_v': (math.radians(1.0), math.radians(15.1))}  # model.md
for q, (amax, vmax) in lim.items():
    t = [float(r['t']) for r in rows]
    x = [float(r[q]) for r in rows]
    v = [float(r['v_' + q]) for r in rows]
    a = [float(r['a_' + q]) for r in rows]
    ex = max(abs(x[k + 1] - x[k] - 0.5 * (v[k] + v[k + 1]) * (t[k + 1] - t[k])) for k in range(len(t) - 1))
    ev = max(abs(v[k + 1] - v[k] - a[k] * (t[k + 1] - t[k])) for k in range(len(t) - 1))
    sx = max(1.0, max(map(abs, x)))
    print('%s: rate -> position %.2e, acceleration -> rate %.2e; peak |v| %.4g (limit %.4g), |a| %.4g (limit %.4g)'
          % (q, ex, ev, max(map(abs, v)), vmax, max(map(abs, a)), amax))
    # the printed digits: 9 of a value, t to 1e-6 s (times a rate or an acceleration)
    if ex > 2e-8 * sx + 2e-6 * vmax or ev > 2e-8 * vmax + 2e-6 * amax:
        print('FAIL: %s: the rate or acceleration does not integrate to the trajectory' % q); bad = 1
    if max(map(abs, v)) > vmax * (1 + 1e-9) or max(map(abs, a)) > amax * (1 + 1e-9):
        print('FAIL: %s: a limit is exceeded' % q); bad = 1
if any(float(r['v_x_v']) or float(r['a_x_v']) for r in rows):
    print('FAIL: the still gantry X moves'); bad = 1
if not max(abs(float(r['v_y_v'])) for r in rows) > 1:
    print('FAIL: the gantry Y does not move (the case does not test the columns)'); bad = 1
sys.exit(bad)
PY
