#!/usr/bin/env bash
# rtg batch gives every move the same status and T (1e-5 relative) whatever
# -j and the order of the rows (issue 13): -j 1, -j 2 and -j 2 on a shuffled
# copy of the same yard moves (cases/yard/gen_yard.py, fixed seed) and their
# twins. The warm starts follow chains of the sorted moves (cli/cmd_batch.c),
# so the plans are in fact the same bits: the test asks for the same T and
# iteration count as printed, and the 1e-5 of the issue is reported. With 3d (issue 17): the 3D moves of cases/moves3d.csv on
# cases/plan_3d.ini and their twins (the container 0.5 m further along Y
# and the trolley starting 0.25 m closer, a neighbour in the gantry axes
# too); N is then unused.
#   batch_determinism.sh RTG SOURCE_DIR [N] [3d]
set -u
rtg=$1
src=$2
n=${3:-16}
mode=${4:-yard}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ "$mode" = 3d ]; then
    grep -v '^#' "$src/cases/moves3d.csv" > "$tmp/yard.csv" || exit 1
    case=$src/cases/plan_3d.ini
    n=$(($(wc -l < "$tmp/yard.csv") - 1))
else
    python3 "$src/cases/yard/gen_yard.py" "$n" 5 > "$tmp/yard.csv" || exit 1
    case=$src/cases/yard/yard.ini
fi
# every move and a twin starting on 0.25 m less cable (3D: the twin's
# container 0.5 m further along Y, its trolley 0.25 m closer): a neighbour
# close enough to warm-start from (WARM_DIST), solved warm or cold depending
# on -j and the order
python3 - "$tmp/yard.csv" "$tmp/moves.csv" "$tmp/shuffled.csv" "$mode" <<'PY'
import random, sys
lines = open(sys.argv[1]).read().splitlines()
head = lines[0].split(",")
body = []
for row in lines[1:]:
    f = row.split(",")
    body.append(row)
    f[0] += "b"
    if sys.argv[4] == "3d":
        ty, d0 = head.index("target_y"), head.index("d0")
        f[ty] = "%.2f" % (float(f[ty] or 0) + 0.5)
        f[d0] = "%.2f" % (float(f[d0]) - 0.25)
    else:
        f[3] = "%.2f" % (float(f[3]) - 0.25)
    body.append(",".join(f))
open(sys.argv[2], "w").write("\n".join([lines[0]] + body) + "\n")
random.Random(3).shuffle(body)
open(sys.argv[3], "w").write("\n".join([lines[0]] + body) + "\n")
PY
for run in "j1 moves 1" "j2 moves 2" "sh shuffled 2"; do
    set -- $run
    "$rtg" batch "$tmp/$2.csv" "$case" -j "$3" --out "$tmp/$1.out" 2>/dev/null
    rc=$?
    if [ "$rc" -gt 1 ] || [ ! -s "$tmp/$1.out" ]; then
        echo "FAIL: batch $1 exit $rc"
        exit 1
    fi
done
python3 - "$tmp/j1.out" "$tmp/j2.out" "$tmp/sh.out" "$((2 * n))" <<'PY'
import csv, sys
runs = [{r["name"]: r for r in csv.DictReader(open(f))} for f in sys.argv[1:4]]
n = int(sys.argv[4])
bad = 0
worst = 0.0
for name, a in runs[0].items():
    for lab, other in (("-j 2", runs[1]), ("shuffled -j 2", runs[2])):
        b = other.get(name)
        if b is None or a["status"] != b["status"]:
            print("FAIL %s: status %s (-j 1) vs %s (%s)" % (name, a["status"], b and b["status"], lab))
            bad += 1
            continue
        if a["status"] == "optimal" and not float(b["residual_skew_deg"]) <= 0.1:
            print("FAIL %s: residual_skew_deg %s (%s) above move.skew_tolerance_deg = 0.1" % (name, b["residual_skew_deg"], lab))
            bad += 1
        if a["status"] == "optimal":
            ta, tb = float(a["T"]), float(b["T"])
            rel = abs(ta - tb) / ta
            worst = max(worst, rel)
            if rel > 1e-5:
                print("FAIL %s: T %.9g (-j 1) vs %.9g (%s), %.2e relative" % (name, ta, tb, lab, rel))
                bad += 1
            elif (a["T"], a["iterations"]) != (b["T"], b["iterations"]):
                print("FAIL %s: T %s in %s iterations (-j 1) vs %s in %s (%s): the chains' plans should be the "
                      "same bits" % (name, a["T"], a["iterations"], b["T"], b["iterations"], lab))
                bad += 1
ok = sum(1 for r in runs[0].values() if r["status"] == "optimal")
print("batch determinism: %d moves (%d optimal), largest T difference %.2e relative, %d mismatches"
      % (len(runs[0]), ok, worst, bad))
if len(runs[0]) != n or any(len(r) != n for r in runs):
    print("FAIL: a summary lacks rows")
    bad += 1
sys.exit(1 if bad else 0)
PY
