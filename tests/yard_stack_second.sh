#!/usr/bin/env bash
# [plan] stack_second_mu_max (issue 13; off by default, not set in
# yard.ini): rtg batch gives every planar move over stacks a second start
# from its own cold guess with this cap of the barrier parameter and keeps
# the lower T. Two moves of gen_yard.py 1000 that cases/yard/yard.ini's one
# start (stack_linear_solver = ldl) plans longer than MUMPS did, planned on
# yard.ini without and with stack_second_mu_max = 5e-3. Checks: every
# plan optimal; with the key each T at most the plan without it (the lower
# of two starts, the first one of which is that plan) and at most MUMPS's
# known answer (1e-5): y00454 40.9594188 s (tests/yard_stack_iters.sh, main
# at 8abf5a8), y00662 24.1630204 s (the 10 000-move yard at bd2ff13: MUMPS,
# its own chain start); without the key (ldl) they were 41.381 and 24.403 s.
#   yard_stack_second.sh RTG SOURCE_DIR
set -u
rtg=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/moves.csv" <<'CSV'
name,start,target,cable_start,cable_end,stacks
y00454,0.00,17.10,6.91,17.50,1.63 4.07 10.36; 4.48 6.92 2.59; 7.33 9.77 10.36; 10.18 12.62 5.18; 13.03 15.47 5.18
y00662,14.25,5.70,4.48,9.73,7.33 9.77 10.36; 10.18 12.62 12.95
CSV
for k in one two; do
    set -- "$rtg" batch "$tmp/moves.csv" "$src/cases/yard/yard.ini" -j 2 --out "$tmp/$k.csv"
    [ $k = two ] && set -- "$@" --set plan.stack_second_mu_max=5e-3
    "$@" > "$tmp/$k.log" 2>&1
    rc=$?
    if [ $rc -ne 0 ]; then
        cat "$tmp/$k.log"
        echo "FAIL: rtg batch ($k start(s)): exit $rc"
        exit 1
    fi
done
python3 - "$tmp/one.csv" "$tmp/two.csv" <<'PY'
import csv, sys
one = {r["name"]: r for r in csv.DictReader(open(sys.argv[1]))}
two = {r["name"]: r for r in csv.DictReader(open(sys.argv[2]))}
T_MUMPS = {"y00454": 40.9594188, "y00662": 24.1630204}
bad = 0
for name, tm in sorted(T_MUMPS.items()):
    a, b = one.get(name), two.get(name)
    if a is None or b is None or a["status"] != "optimal" or b["status"] != "optimal":
        print("FAIL %s: one start %s, two %s" % (name, a and a["status"], b and b["status"]))
        bad += 1
        continue
    T1, T2 = float(a["T"]), float(b["T"])
    ok = T2 <= T1 and T2 <= tm * (1 + 1e-5)
    print("%s %s: one start T = %.6f s (%s iterations), two %.6f s (%s), MUMPS's %.6f s (%+.3f %%)" %
          ("ok  " if ok else "FAIL", name, T1, a["iterations"], T2, b["iterations"], tm, 100 * (T2 / tm - 1)))
    bad += not ok
sys.exit(1 if bad else 0)
PY
