#!/usr/bin/env bash
# A guard of the Ipopt iterations over stacks (issue 13): five moves of
# gen_yard.py 1000 with median and high iteration counts (1 to 5 stacks),
# planned cold by rtg batch on cases/yard/yard.ini: each optimal, T_rigid <=
# T <= T_measured (1 + 1e-5), and the iterations of all five at most the
# measured total + 5 %. Measured at main 8abf5a8 (`rtg batch --cold -j 2` of
# these rows): y00044 73, y00736 91, y00622 166, y00905 224, y00454 279
# iterations, 833 in all; T below. Where the time of a stack move goes (a
# cold plan, callgrind): 70-78 % MUMPS (factorisations 42-50 %, about 1.6
# a iteration with the inertia corrections of SR1), 14-17 % the NLP's rows
# and RK4 sensitivities, the rest Ipopt and the re-flight (README).
# The guard is MUMPS's (the method measured): stack_linear_solver = mumps,
# though yard.ini sets ldl since issue 13's stack_warm (with ldl the five
# take 759 iterations, and y00454 ends at another local optimum, 41.381 s,
# +1.03 %; with stack_second_mu_max = 5e-3 at 40.571 s: yard_stack_second.sh).
#   yard_stack_iters.sh RTG SOURCE_DIR
set -u
rtg=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/moves.csv" <<'CSV'
name,start,target,cable_start,cable_end,stacks
y00044,0.00,5.70,6.74,14.91,1.63 4.07 7.77
y00736,8.55,2.85,4.91,14.91,4.48 6.92 10.36
y00622,2.85,17.10,4.90,7.14,4.48 6.92 2.59; 7.33 9.77 10.36; 10.18 12.62 2.59; 13.03 15.47 5.18
y00905,0.00,8.55,4.61,12.32,1.63 4.07 12.95; 4.48 6.92 12.95
y00454,0.00,17.10,6.91,17.50,1.63 4.07 10.36; 4.48 6.92 2.59; 7.33 9.77 10.36; 10.18 12.62 5.18; 13.03 15.47 5.18
CSV
cat > "$tmp/measured.csv" <<'CSV'
y00044,22.59533869
y00736,28.24291515
y00622,20.68939871
y00905,33.75514753
y00454,40.9594188
CSV
"$rtg" batch "$tmp/moves.csv" "$src/cases/yard/yard.ini" --set plan.stack_linear_solver=mumps -j 2 --cold \
    --out "$tmp/out.csv" > "$tmp/log" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
    cat "$tmp/log"
    echo "FAIL: rtg batch exit $rc"
    exit 1
fi
python3 - "$tmp/out.csv" "$tmp/measured.csv" 833 <<'PY'
import csv, sys
out = {r["name"]: r for r in csv.DictReader(open(sys.argv[1]))}
cap = 1.05 * int(sys.argv[3])
bad = 0
total = 0
for name, tm in csv.reader(open(sys.argv[2])):
    r = out.get(name)
    if r is None or r["status"] != "optimal":
        print("FAIL %s: %s" % (name, r and r["message"]))
        bad += 1
        continue
    T, Tr, tm = float(r["T"]), float(r["T_rigid"]), float(tm)
    it = int(r["iterations"])
    total += it
    ok = Tr * (1 - 1e-9) <= T <= tm * (1 + 1e-5)
    print("%s %s: T = %.6f s, T_rigid %.6f s, measured %.6f s (%+.4f %%), %d iterations" %
          ("ok  " if ok else "FAIL", name, T, Tr, tm, 100 * (T / tm - 1), it))
    bad += not ok
ok = total <= cap
print("%s iterations, all five: %d (at most %.0f: measured 833 + 5 %%)" % ("ok  " if ok else "FAIL", total, cap))
bad += not ok
sys.exit(1 if bad else 0)
PY
