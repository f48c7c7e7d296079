#!/bin/bash
# bench3d_check.sh RTG CASES_DIR: the 3D table of rtg bench (issue 17).
# Checks, per move of cases/moves3d.csv on cases/plan_3d.ini:
#   T_rigid <= T_opt < T_seq (the slowest axis alone <= the 3D plan < the
#   axes one after another);
#   T_rigid and T_seq recomputed here from the CSV's axis travels with the
#   bang-coast-bang formula at the thesis's limits (gantry 0.25 m/s^2, 2.23
#   m/s; yaw 1 deg/s^2, 15.1 deg/s; trolley 0.25, 0.87; hoist 0.1, 0.452:
#   ../shared/model.md), to 1e-9 relative;
#   saved_pct = 100 (T_seq - T_opt) / T_seq to 1e-6 %;
#   T_opt against an independent `rtg plan` of the same move (the moves
#   file's cells given as --set move.KEY=VALUE) to 1e-5 s;
#   residual sway <= 1 mm, skew <= 0.1 deg;
# the tracking controller's columns (the shipped cases/tuned_noreplan.fll by
# default, tuner/track3d.c): every move landed within 5 mm in X and Y and
# 0.05 deg of skew on the nominal plant, T_land <= 1.05 T_opt and the
# ratio column = T_land / T_opt; --no-tuned: no controller columns;
# and the command line: a 3D case alone gives the same table (default
# moves), --d0 with the 3D table is a usage error (exit 2).
set -u
RTG=$1
CASES=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
nice -n 5 "$RTG" bench --moves3d "$CASES/moves3d.csv" "$CASES/plan_3d.ini" --out "$T/b.csv" -j 1 >"$T/table.txt" 2>"$T/err.txt"
rc=$?
cat "$T/table.txt"
if [ $rc -ne 0 ]; then echo "FAIL: rtg bench --moves3d exit $rc"; cat "$T/err.txt"; exit 1; fi
python3 - "$T/b.csv" "$CASES/moves3d.csv" >"$T/plans.txt" <<'PY' || fail=1
import csv, math, sys
lim = {'dx_v': (0.25, 2.23), 'dy_v': (0.25, 2.23), 'dtheta_v_deg': (1.0, 15.1), 'dx_T': (0.25, 0.87), 'dl': (0.1, 0.452)}
def bcb(d, a, v):
    d = abs(d)
    return 2 * math.sqrt(d / a) if d <= v * v / a else d / v + v / a
rows = list(csv.DictReader(open(sys.argv[1])))
moves = {r['name']: r for r in csv.DictReader(l for l in open(sys.argv[2]) if l.strip() and not l.startswith('#'))}
bad = 0
def check(ok, what):
    global bad
    if not ok:
        print('FAIL: ' + what, file=sys.stderr); bad = 1
check(len(rows) == len(moves) and len(rows) >= 8, 'rows %d vs moves %d' % (len(rows), len(moves)))
for r in rows:
    n = r['name']
    check(r['status'] == 'optimal', n + ': not optimal')
    Tr, Ts, To, sv = (float(r[k]) for k in ('T_rigid', 'T_seq', 'T_opt', 'saved_pct'))
    t = [bcb(float(r[k]), *lim[k]) for k in lim]
    check(abs(Tr - max(t)) <= 1e-9 * Tr, '%s: T_rigid %.10g vs max of the axes %.10g' % (n, Tr, max(t)))
    check(abs(Ts - sum(t)) <= 1e-9 * Ts, '%s: T_seq %.10g vs sum of the axes %.10g' % (n, Ts, sum(t)))
    check(Tr <= To < Ts, '%s: not T_rigid %.10g <= T_opt %.10g < T_seq %.10g' % (n, Tr, To, Ts))
    check(abs(sv - 100 * (Ts - To) / Ts) <= 1e-6, '%s: saved %.10g %%' % (n, sv))
    check(float(r['residual_sway_m']) <= 1e-3 and float(r['residual_skew_deg']) <= 0.1, n + ': sway or skew')
    Tl, rt, ex, ey, sk = (float(r[k]) for k in ('T_land_tuned', 'T_land_over_T_opt', 'eps_x_tuned_m', 'eps_y_tuned_m',
                                                 'skew_land_tuned_deg'))
    check(r['within_tuned'] == '1' and abs(ex) <= 0.005 and abs(ey) <= 0.005 and abs(sk) <= 0.05,
          '%s: tuned controller eps (%g, %g) mm, skew %g deg' % (n, 1e3 * ex, 1e3 * ey, sk))
    check(abs(rt - Tl / To) <= 1e-8 and Tl <= 1.05 * To, '%s: T_land %g s, ratio %g, T_opt %g s' % (n, Tl, rt, To))
    m = moves[n]
    sets = ' '.join('--set move.%s=%s' % (k, v) for k, v in m.items() if k != 'name' and v != '')
    print('%s %.12g %s' % (n, To, sets))
sys.exit(bad)
PY
while read -r name Topt sets; do
    # shellcheck disable=SC2086
    nice -n 5 "$RTG" plan "$CASES/plan_3d.ini" $sets --json "$T/p.json" --out /dev/null 2>"$T/perr.txt"
    rc=$?
    Tp=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["T"])' "$T/p.json" 2>/dev/null)
    if [ $rc -ne 0 ] || ! python3 -c 'import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); sys.exit(abs(a - b) > 1e-5)' "$Topt" "$Tp"; then
        echo "FAIL: $name: rtg plan ($sets) exit $rc, T = $Tp s against the bench's $Topt s"; cat "$T/perr.txt"; fail=1
    else
        echo "$name: bench T_opt $Topt s, rtg plan $Tp s"
    fi
done <"$T/plans.txt"
nice -n 5 "$RTG" bench "$CASES/plan_3d.ini" --out "$T/c.csv" -j 2 >/dev/null 2>&1 || { echo "FAIL: rtg bench CASE_3D"; fail=1; }
if ! python3 - "$T/b.csv" "$T/c.csv" <<'PY'
import csv, sys
a = [(r['name'], r['T_opt']) for r in csv.DictReader(open(sys.argv[1]))]
b = [(r['name'], r['T_opt']) for r in csv.DictReader(open(sys.argv[2]))]
sys.exit(a != b)
PY
then echo "FAIL: rtg bench plan_3d.ini (default moves, -j 2) differs from --moves3d moves3d.csv -j 1"; fail=1; fi
nice -n 5 "$RTG" bench --moves3d "$CASES/moves3d.csv" --no-tuned --out "$T/n.csv" -j 2 >/dev/null 2>&1 ||
    { echo "FAIL: rtg bench --moves3d --no-tuned"; fail=1; }
if head -1 "$T/n.csv" | grep -q T_land_tuned; then echo "FAIL: --no-tuned has controller columns"; fail=1; fi
"$RTG" bench "$CASES/plan_3d.ini" --d0 3 >/dev/null 2>&1
rc=$?
[ $rc -eq 2 ] || { echo "FAIL: --d0 with the 3D table: exit $rc, not 2"; fail=1; }
[ $fail -eq 0 ] && echo "bench3d: all checks passed"
exit $fail
