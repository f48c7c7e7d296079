#!/usr/bin/env bash
# Moves over stacks do not plan longer than the method before (issue 13):
# yard moves of gen_yard.py 1000 (the rows below), planned by rtg batch on
# cases/yard/yard.ini, each optimal with T_rigid <= T <= T_before (1 + 1e-5),
# T_before the known answer of an independent run: main at f14e994 (Ipopt's
# uncapped adaptive barrier parameter over stacks, [plan] stack_mu_max
# before it existed), `rtg batch` of the same rows. y00045 and y00360 planned
# the same there as now; the others went to a shorter local optimum with
# the capped barrier parameter (y00199 28.81 s, y00294 45.56 s, y00662
# 24.16 s, y00178 26.24 s); a change that loses them fails here.
#   yard_stack_T.sh RTG SOURCE_DIR
set -u
rtg=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/moves.csv" <<'CSV'
name,start,target,cable_start,cable_end,stacks
y00045,0.00,8.55,4.79,14.91,1.63 4.07 5.18; 4.48 6.92 5.18
y00178,17.10,11.40,5.10,9.73,13.03 15.47 12.95
y00199,0.00,14.25,4.38,12.32,1.63 4.07 12.95; 4.48 6.92 10.36; 7.33 9.77 10.36; 10.18 12.62 2.59
y00294,2.85,14.25,5.76,17.50,4.48 6.92 12.95; 7.33 9.77 7.77; 10.18 12.62 2.59
y00360,17.10,2.85,5.30,12.32,4.48 6.92 2.59; 7.33 9.77 10.36; 10.18 12.62 5.18; 13.03 15.47 12.95
y00662,14.25,5.70,4.48,9.73,7.33 9.77 10.36; 10.18 12.62 12.95
CSV
cat > "$tmp/before.csv" <<'CSV'
y00045,26.92987091
y00178,26.28722837
y00199,29.8481007
y00294,45.90062461
y00360,32.8646764
y00662,24.4032973
CSV
"$rtg" batch "$tmp/moves.csv" "$src/cases/yard/yard.ini" -j 2 --out "$tmp/out.csv" > "$tmp/log" 2>&1
rc=$?
if [ $rc -ne 0 ]; then
    cat "$tmp/log"
    echo "FAIL: rtg batch exit $rc"
    exit 1
fi
python3 - "$tmp/out.csv" "$tmp/before.csv" <<'PY'
import csv, sys
out = {r["name"]: r for r in csv.DictReader(open(sys.argv[1]))}
bad = 0
for name, tb in csv.reader(open(sys.argv[2])):
    r = out.get(name)
    if r is None or r["status"] != "optimal":
        print("FAIL %s: %s" % (name, r and r["message"]))
        bad += 1
        continue
    T, Tr, tb = float(r["T"]), float(r["T_rigid"]), float(tb)
    ok = Tr * (1 - 1e-9) <= T <= tb * (1 + 1e-5)
    print("%s %s: T = %.6f s, T_rigid %.6f s, before %.6f s (%+.3f %%), %s iterations" %
          ("ok  " if ok else "FAIL", name, T, Tr, tb, 100 * (T / tb - 1), r["iterations"]))
    bad += not ok
sys.exit(1 if bad else 0)
PY
