#!/usr/bin/env bash
# The LDL^T behind Ipopt's MA27 interface (issue 13, planner/ma27_ldl.c)
# against MUMPS (the default) on yard moves of cases/yard/yard.ini:
#   yard_ldl.sh RTG SOURCE_DIR stack|plain
# stack: [plan] stack_linear_solver = ldl on moves over stacks of
#   gen_yard.py 1000 (1-4 stacks, each solved by the stack NLP, not by the
#   plain-first plan, so that the solver is used; the moves that any change
#   of rounding moves between local optima, README, are not here);
#   y00044's plain-first solve (a plain move's) on MUMPS:
#   plain_linear_solver = mumps, since yard.ini has ldl.
# plain: [plan] plain_linear_solver = ldl on plain moves (no stacks: the
#   first twelve of gen_yard.py 10000 and y00043 of gen_yard.py 120 3, which
#   BFGS does not plan and the last attempt's SR1 does, 688 iterations; BFGS's
#   low-rank rows of limited_memory_aug_solver = extended in the dense tail).
# Checks: every move optimal with both, T within 1e-5 relative of MUMPS's
# (rtg batch, warm), and Ipopt says which solver it ran for one move: ma27
# with ldl, never with the default.
set -u
rtg=$1
src=$2
kind=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
case $kind in
stack)
    key=stack_linear_solver
    one=(y00044 --set move.target=5.70 --set move.d0=-5.70 --set move.cable_start=6.74 --set move.cable_end=14.91
         --set "plan.stacks=1.63 4.07 7.77" --set plan.plain_linear_solver=mumps)
    cat > "$tmp/moves.csv" <<'CSV'
name,start,target,cable_start,cable_end,stacks
y00044,0.00,5.70,6.74,14.91,1.63 4.07 7.77
y00066,17.10,5.70,5.96,7.14,7.33 9.77 10.36; 10.18 12.62 5.18; 13.03 15.47 12.95
y00070,2.85,17.10,4.54,17.50,4.48 6.92 5.18; 7.33 9.77 12.95; 10.18 12.62 12.95; 13.03 15.47 2.59
y00149,14.25,5.70,4.03,9.73,7.33 9.77 5.18; 10.18 12.62 12.95
CSV
    ;;
plain)
    key=plain_linear_solver
    one=(y00001 --set move.target=8.55 --set move.d0=-2.85 --set move.cable_start=6.06 --set move.cable_end=14.91)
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
    ;;
*)
    echo "usage: yard_ldl.sh RTG SOURCE_DIR stack|plain" >&2
    exit 2
    ;;
esac
for ls in mumps ldl; do
    "$rtg" batch "$tmp/moves.csv" "$src/cases/yard/yard.ini" -j 2 --set plan.$key=$ls \
        --out "$tmp/$ls.csv" > "$tmp/$ls.log" 2>&1
    rc=$?
    if [ $rc -ne 0 ]; then
        cat "$tmp/$ls.log"
        echo "FAIL: rtg batch with $key = $ls: exit $rc"
        exit 1
    fi
done
bad=0
for ls in mumps ldl; do
    "$rtg" plan "$src/cases/yard/yard.ini" "${one[@]:1}" --set plan.$key=$ls --set plan.print_level=5 \
        --out /dev/null > "$tmp/p_$ls.log" 2>&1
    n27=$(grep -c "running with linear solver ma27" "$tmp/p_$ls.log")
    want=0
    [ $ls = ldl ] && want=1
    if [ "$n27" -ne $want ]; then
        echo "FAIL: ${one[0]} with $key = $ls: Ipopt ran ma27 $n27 times, expected $want"
        bad=1
    else
        echo "ok   ${one[0]} with $key = $ls: Ipopt ran ma27 $n27 times"
    fi
done
python3 - "$tmp/mumps.csv" "$tmp/ldl.csv" "$tmp/moves.csv" <<'PY' || bad=1
import csv, sys
m = {r["name"]: r for r in csv.DictReader(open(sys.argv[1]))}
l = {r["name"]: r for r in csv.DictReader(open(sys.argv[2]))}
want = sum(1 for _ in csv.DictReader(open(sys.argv[3])))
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
if len(m) != want:
    print("FAIL: %d moves planned, expected %d" % (len(m), want))
    bad += 1
sys.exit(1 if bad else 0)
PY
exit $bad
