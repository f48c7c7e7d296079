#!/usr/bin/env bash
# rtg batch's warm starts never plan a move worse than its own cold start
# (issue 13): the plain moves of a yard (cases/yard/gen_yard.py, fixed seed,
# the stacks left out: the slow moves are not what this checks) and a twin
# of each 0.3 m further (the start cable), planned by `rtg batch` (greedy
# chains of neighbours, warm solves capped, cli/cmd_batch.c) and by
# `rtg batch --cold` (every move from its own cold start). Every move must be
# optimal both ways, its warm T at most 1e-5 (relative) above its cold T, and
# the warm starts must save iterations over the whole batch. Not quite
# every move: the sway-limited moves (T ~7 % over T_rigid) have local
# optima about 2e-4 apart, and a warm start can end at another one than the
# cold start (y00020b here: 2.2e-4 above the cold plan, which needed its
# retries, 711 iterations, to find it; main's batch has y00599 of the
# 1000-move yard 1.3e-4 above): one move in a hundred (at least one) may be
# above by up to 5e-4, and the test says which.
#   batch_cold.sh RTG SOURCE_DIR [N]
set -u
rtg=$1
src=$2
n=${3:-60}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$src/cases/yard/gen_yard.py" "$n" 7 > "$tmp/yard.csv" || exit 1
python3 - "$tmp/yard.csv" "$tmp/moves.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
w = csv.writer(open(sys.argv[2], "w"), lineterminator="\n")
w.writerow(rows[0])
for r in rows[1:]:
    r[5] = ""
    w.writerow(r)
    t = list(r)
    t[0] += "b"
    t[3] = "%.2f" % (float(t[3]) - 0.3 if float(t[3]) > 5.5 else float(t[3]) + 0.3)
    w.writerow(t)
PY
case=$src/cases/yard/yard.ini
for run in "warm" "cold --cold"; do
    set -- $run
    "$rtg" batch "$tmp/moves.csv" "$case" -j 2 ${2:-} --out "$tmp/$1.out" 2>/dev/null
    rc=$?
    if [ "$rc" -gt 1 ] || [ ! -s "$tmp/$1.out" ]; then
        echo "FAIL: batch ($1) exit $rc"
        exit 1
    fi
done
python3 - "$tmp/warm.out" "$tmp/cold.out" "$((2 * n))" <<'PY'
import csv, sys
warm, cold = ({r["name"]: r for r in csv.DictReader(open(f))} for f in sys.argv[1:3])
n = int(sys.argv[3])
bad = 0
worst = -1.0
above = []
iw = ic = 0
for name, c in cold.items():
    w = warm.get(name)
    if w is None or c["status"] != "optimal" or w["status"] != "optimal":
        print("FAIL %s: %s warm, %s cold" % (name, w and w["status"], c["status"]))
        bad += 1
        continue
    rel = (float(w["T"]) - float(c["T"])) / float(c["T"])
    worst = max(worst, rel)
    if rel > 5e-4:
        print("FAIL %s: T %s warm vs %s cold, %.2e relative above" % (name, w["T"], c["T"], rel))
        bad += 1
    elif rel > 1e-5:
        print("note %s: T %s warm vs %s cold, %.2e relative above (another local optimum)" % (name, w["T"], c["T"], rel))
        above.append(name)
    iw += int(w["iterations"])
    ic += int(c["iterations"])
print("batch warm vs cold: %d moves, warm T at most %.2e relative above cold, iterations %d warm vs %d cold"
      % (len(cold), worst, iw, ic))
if len(above) > max(1, n // 100):
    print("FAIL: %d moves above their cold T by more than 1e-5 (at most %d)" % (len(above), max(1, n // 100)))
    bad += 1
if len(cold) != n or len(warm) != n:
    print("FAIL: a summary lacks rows")
    bad += 1
if not iw < ic:
    print("FAIL: the warm starts took %d iterations, the cold ones %d" % (iw, ic))
    bad += 1
sys.exit(1 if bad else 0)
PY
