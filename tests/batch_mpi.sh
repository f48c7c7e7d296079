#!/usr/bin/env bash
# rtg batch under mpirun (an RTG_MPI build, issue 13) against -j: 2 ranks (rank
# 0 hands out, rank 1 plans: the order and warm starts of -j 1) give the same
# summary as -j 1 byte for byte but the solve_s column (a time); 3 ranks (two
# planners, as -j 2) the same status and T within 1e-5 relative for every
# move, rows in input order; a bad moves file is exit 2 on every rank, with
# nothing written.
#   batch_mpi.sh RTG MPIEXEC SOURCE_DIR
set -u
rtg=$1
mpiexec=$2
src=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
moves=$src/tests/data/moves12.csv
case=$src/cases/ch7.ini
fail=0
"$rtg" batch "$moves" "$case" -j 1 --out "$tmp/j1.csv" 2> /dev/null || { echo "FAIL: -j 1 exit $?"; exit 1; }
"$mpiexec" -n 2 --oversubscribe "$rtg" batch "$moves" "$case" --out "$tmp/m2.csv" 2> "$tmp/m2.err" ||
    { echo "FAIL: mpirun -n 2 exit $?"; cat "$tmp/m2.err"; exit 1; }
"$mpiexec" -n 3 --oversubscribe "$rtg" batch "$moves" "$case" --out "$tmp/m3.csv" 2> "$tmp/m3.err" ||
    { echo "FAIL: mpirun -n 3 exit $?"; cat "$tmp/m3.err"; exit 1; }
# everything but solve_s (found by its header: residual_skew_deg came before it),
# CSV-aware (the message is quoted)
strip() {
    python3 -c 'import csv, sys
w = csv.writer(sys.stdout, lineterminator="\n")
rows = list(csv.reader(open(sys.argv[1])))
k = rows[0].index("solve_s")
for r in rows: w.writerow(r[:k] + r[k + 1:])' "$1"
}
if cmp -s <(strip "$tmp/j1.csv") <(strip "$tmp/m2.csv"); then
    echo "mpirun -n 2: summary identical to -j 1 (but solve_s), $(($(wc -l < "$tmp/j1.csv") - 1)) rows"
else
    echo "FAIL: mpirun -n 2 differs from -j 1:"
    diff <(strip "$tmp/j1.csv") <(strip "$tmp/m2.csv") | head
    fail=1
fi
python3 - "$tmp/j1.csv" "$tmp/m3.csv" <<'PY' || fail=1
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
bad = 0
if [r["name"] for r in a] != [r["name"] for r in b]:
    print("FAIL: mpirun -n 3: rows not in input order")
    sys.exit(1)
worst = 0.0
for x, y in zip(a, b):
    if x["status"] != y["status"]:
        print("FAIL %s: status %s vs %s" % (x["name"], x["status"], y["status"]))
        bad += 1
    elif x["status"] == "optimal":
        rel = abs(float(x["T"]) - float(y["T"])) / float(x["T"])
        worst = max(worst, rel)
        if rel > 1e-5:
            print("FAIL %s: T %s vs %s" % (x["name"], x["T"], y["T"]))
            bad += 1
print("mpirun -n 3: %d rows in input order, statuses equal, largest T difference %.2e relative" % (len(a), worst))
sys.exit(1 if bad else 0)
PY
"$mpiexec" -n 2 --oversubscribe "$rtg" batch "$tmp/none.csv" "$case" --out "$tmp/bad.csv" > /dev/null 2> "$tmp/bad.err"
rc=$?
n=$(grep -c 'cannot open' "$tmp/bad.err")
if [ "$rc" -ne 2 ] || [ -e "$tmp/bad.csv" ] || [ "$n" -ne 1 ]; then
    echo "FAIL: a missing moves file under mpirun: exit $rc (want 2), $n messages (want 1), output $( [ -e "$tmp/bad.csv" ] && echo written || echo none)"
    fail=1
else
    echo "mpirun -n 2 with a missing moves file: exit 2, one message, nothing written"
fi
exit $fail
