#!/usr/bin/env bash
# [plan] plain_linear_solver = ldl (issue 13, planner/ma27_ldl.c): plain
# yard moves (no stacks: the first twelve of gen_yard.py 10000 and y00043 of
# gen_yard.py 120 3, which BFGS does not plan and the last attempt's SR1
# does, 688 iterations) planned by rtg batch on cases/yard/yard.ini with
# MUMPS (the default) and with the LDL^T behind Ipopt's MA27 interface
# (BFGS's low-rank rows of limited_memory_aug_solver = extended in the
# dense tail): each optimal with both, T within 1e-5 relative of MUMPS's,
# and Ipopt says which solver it ran for a plain move: ma27 with ldl, never
# with the default.
#   yard_plain_ldl.sh RTG SOURCE_DIR
set -u
rtg=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/moves.csv" <<'CSV'
name,start,target,cable_start,cable_end,stacks
y00001,5.70,8.55,6.06,14.91,
y00002,14.25,2.85,6.61,14.91,
y00003,11.40,2.85,6.23,17.50,
y00004,17.10,14.25,5.83,17.50,
y00005,17.10,2.85,4.25,12.32,
y00006,14.25,8.55,6.85,12.32,
y00007,2.85,11.40,6.69,7.14,
y00008,8.55,17.10,5.09,9.73,
y00009,14.25,0.00,5.04,7.14,
y00010,5.70,17.10,5.35,7.14,
y00011,2.85,11.40,6.03,9.73,
y00012,5.70,2.85,4.54,12.32,
y00043s3,17.10,5.70,5.39,9.73,
CSV
for ls in mumps ldl; do
    "$rtg" batch "$tmp/moves.csv" "$src/cases/yard/yard.ini" -j 2 --set plan.plain_linear_solver=$ls \
        --out "$tmp/$ls.csv" > "$tmp/$ls.log" 2>&1
    rc=$?
    if [ $rc -ne 0 ]; then
        cat "$tmp/$ls.log"
        echo "FAIL: rtg batch with plain_linear_solver = $ls: exit $rc"
        exit 1
    fi
done
bad=0
for ls in mumps ldl; do
    "$rtg" plan "$src/cases/yard/yard.ini" --set move.target=8.55 --set move.d0=-2.85 --set move.cable_start=6.06 \
        --set move.cable_end=14.91 --set plan.plain_linear_solver=$ls --set plan.print_level=5 \
        --out /dev/null > "$tmp/p_$ls.log" 2>&1
    n27=$(grep -c "running with linear solver ma27" "$tmp/p_$ls.log")
    want=0
    [ $ls = ldl ] && want=1
    if [ "$n27" -ne $want ]; then
        echo "FAIL: y00001 with plain_linear_solver = $ls: Ipopt ran ma27 $n27 times, expected $want"
        bad=1
    else
        echo "ok   y00001 with plain_linear_solver = $ls: Ipopt ran ma27 $n27 times"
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
if len(m) != 13:
    print("FAIL: %d moves planned, expected 13" % len(m))
    bad += 1
sys.exit(1 if bad else 0)
PY
exit $bad
