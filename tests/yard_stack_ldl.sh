#!/usr/bin/env bash
# [plan] stack_linear_solver = ldl (issue 13, planner/ma27_ldl.c): moves
# over stacks of gen_yard.py 1000 (the rows below: 1-4 stacks, each solved
# by the stack NLP, not by the plain-first plan, so that the solver is used)
# planned by rtg batch on cases/yard/yard.ini with MUMPS (the default) and
# with the LDL^T behind Ipopt's MA27 interface: each optimal with both, T
# within 1e-5 relative of MUMPS's (the same local optimum; the moves that
# any change of rounding moves between local optima, README, are not here),
# and Ipopt says which solver it ran: ma27 for the stack NLP with ldl, never
# with the default (y00044's plain-first solve, a plain move's, on MUMPS:
# plain_linear_solver = mumps; yard.ini has ldl, yard_plain_ldl.sh).
#   yard_stack_ldl.sh RTG SOURCE_DIR
set -u
rtg=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/moves.csv" <<'CSV'
name,start,target,cable_start,cable_end,stacks
y00044,0.00,5.70,6.74,14.91,1.63 4.07 7.77
y00066,17.10,5.70,5.96,7.14,7.33 9.77 10.36; 10.18 12.62 5.18; 13.03 15.47 12.95
y00070,2.85,17.10,4.54,17.50,4.48 6.92 5.18; 7.33 9.77 12.95; 10.18 12.62 12.95; 13.03 15.47 2.59
y00149,14.25,5.70,4.03,9.73,7.33 9.77 5.18; 10.18 12.62 12.95
CSV
for ls in mumps ldl; do
    "$rtg" batch "$tmp/moves.csv" "$src/cases/yard/yard.ini" -j 2 --set plan.stack_linear_solver=$ls \
        --out "$tmp/$ls.csv" > "$tmp/$ls.log" 2>&1
    rc=$?
    if [ $rc -ne 0 ]; then
        cat "$tmp/$ls.log"
        echo "FAIL: rtg batch with stack_linear_solver = $ls: exit $rc"
        exit 1
    fi
done
bad=0
for ls in mumps ldl; do
    "$rtg" plan "$src/cases/yard/yard.ini" --set move.target=5.70 --set move.d0=-5.70 --set move.cable_start=6.74 \
        --set move.cable_end=14.91 --set "plan.stacks=1.63 4.07 7.77" --set plan.stack_linear_solver=$ls \
        --set plan.plain_linear_solver=mumps --set plan.print_level=5 --out /dev/null > "$tmp/p_$ls.log" 2>&1
    n27=$(grep -c "running with linear solver ma27" "$tmp/p_$ls.log")
    want=0
    [ $ls = ldl ] && want=1
    if [ "$n27" -ne $want ]; then
        echo "FAIL: y00044 with stack_linear_solver = $ls: Ipopt ran ma27 $n27 times, expected $want"
        bad=1
    else
        echo "ok   y00044 with stack_linear_solver = $ls: Ipopt ran ma27 $n27 times"
    fi
done
python3 - "$tmp/mumps.csv" "$tmp/ldl.csv" <<'PY' || bad=1
import csv, sys
m = {r["name"]: r for r in csv.DictReader(open(sys.argv[1]))}
l = {r["name"]: r for r in csv.DictReader(open(sys.argv[2]))}
bad = 0
for name in sorted(m):
    a, b = m[name], l.get(name)
    if a["status"] != "optimal" or b is None or b["status"] != "optimal":
        print("FAIL %s: mumps %s, ldl %s" % (name, a["status"], b and b["status"]))
        bad += 1
        continue
    Ta, Tb = float(a["T"]), float(b["T"])
    ok = abs(Tb / Ta - 1) <= 1e-5
    print("%s %s: T mumps %.6f s, ldl %.6f s (%+.2e), iterations %s / %s" %
          ("ok  " if ok else "FAIL", name, Ta, Tb, Tb / Ta - 1, a["iterations"], b["iterations"]))
    bad += not ok
sys.exit(1 if bad else 0)
PY
exit $bad
