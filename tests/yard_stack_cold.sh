#!/usr/bin/env bash
# [plan] stack_warm = 0 (cases/yard/yard.ini, issue 13): rtg batch plans
# every move over stacks from its own cold start, so a move's plan does not
# depend on its neighbours. The moves: the seven of gen_yard.py 10000 over
# the stack 7.33 9.77 12.95 (one chain in the yard's batch). Checks:
#   - every move optimal, and its T and iterations in the batch the same
#     as planned alone (a batch of that row only);
#   - y01050 no longer than MUMPS's plan of it (T_mumps, the known answer
#     of an independent run: the 10 000-move yard at bd2ff13, MUMPS over
#     stacks, warm chains; 47.24037713 s) by more than 1e-5: with
#     stack_linear_solver = ldl and the warm chains (stack_warm = 1) it
#     planned at 67.35 s there (+42.6 %, from a neighbour's start).
# Extra arguments are passed to rtg batch (e.g. --set plan.stack_warm=1
# to see the check fail).
#   yard_stack_cold.sh RTG SOURCE_DIR [--set KEY=VALUE]...
set -u
rtg=$1
src=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/moves.csv" <<'CSV'
name,start,target,cable_start,cable_end,stacks
y01050,5.70,11.40,6.51,17.50,7.33 9.77 12.95
y01478,5.70,11.40,6.35,7.14,7.33 9.77 12.95
y04346,11.40,5.70,6.72,7.14,7.33 9.77 12.95
y06375,5.70,11.40,6.50,7.14,7.33 9.77 12.95
y07416,5.70,11.40,4.67,17.50,7.33 9.77 12.95
y08641,11.40,5.70,5.29,9.73,7.33 9.77 12.95
y09394,11.40,5.70,6.81,7.14,7.33 9.77 12.95
CSV
"$rtg" batch "$tmp/moves.csv" "$src/cases/yard/yard.ini" "$@" -j 2 --out "$tmp/all.csv" > "$tmp/all.log" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
    cat "$tmp/all.log"
    echo "FAIL: rtg batch of the seven moves: exit $rc"
    exit 1
fi
tail -n +2 "$tmp/moves.csv" | while IFS= read -r line; do
    name=${line%%,*}
    { head -1 "$tmp/moves.csv"; echo "$line"; } > "$tmp/$name.csv"
    "$rtg" batch "$tmp/$name.csv" "$src/cases/yard/yard.ini" "$@" -j 1 --out "$tmp/$name.out" > "$tmp/$name.log" 2>&1
done
python3 - "$tmp" <<'PY'
import csv, os, sys
tmp = sys.argv[1]
T_MUMPS = {"y01050": 47.24037713}
rows = list(csv.DictReader(open(os.path.join(tmp, "all.csv"))))
bad = 0
if len(rows) != 7:
    print("FAIL: %d rows, expected 7" % len(rows))
    bad += 1
for r in rows:
    name = r["name"]
    try:
        one = next(csv.DictReader(open(os.path.join(tmp, name + ".out"))))
    except (OSError, StopIteration):
        print("FAIL %s: not planned alone" % name)
        bad += 1
        continue
    ok = r["status"] == "optimal" and one["status"] == "optimal" and r["T"] == one["T"] and \
        r["iterations"] == one["iterations"]
    print("%s %s: in the batch %s T = %s s, %s iterations; alone %s T = %s s, %s iterations" %
          ("ok  " if ok else "FAIL", name, r["status"], r["T"], r["iterations"], one["status"], one["T"],
           one["iterations"]))
    bad += not ok
    if name in T_MUMPS and r["status"] == "optimal":
        T, Tm = float(r["T"]), T_MUMPS[name]
        ok = T <= Tm * (1 + 1e-5)
        print("%s %s: T = %.6f s, MUMPS's %.6f s (%+.3f %%)" % ("ok  " if ok else "FAIL", name, T, Tm,
                                                              100 * (T / Tm - 1)))
        bad += not ok
sys.exit(1 if bad else 0)
PY
