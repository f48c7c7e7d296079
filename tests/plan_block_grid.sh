#!/bin/bash
# plan_block_grid.sh RTG TEST_PLAN CASES_DIR: a block given as a bay x row
# grid of tier counts ([plan] block_file, issue 17).
# 1. The stacks the planner gets from cases/yard3d_block.csv and a test
#    grid (test_plan stacks) are those of an independent conversion written here in Python
#    (runs of equal cells along X per bay, then equal runs of consecutive
#    bays, merged only where no footprint of the load fits in the gap),
#    for the laden case and for the empty spreader (no container length:
#    bays with gaps do not merge); and, cell by cell, every loaded cell's
#    centre lies in exactly one stack of its height, no empty cell's in any.
# 2. A hand-derived grid of cases/block3d_stacks.csv gives exactly its two
#    rectangles (the same doubles), and the same plan byte for byte.
# 3. Bad grids and keys: exit 2, "file:line:column:" for a bad cell.
# 4. cases/yard3d.ini plans optimal; rtg simulate of its replay case keeps
#    the load's underside stack_margin - 1 mm above every loaded cell's
#    container its footprint overlaps (cells from the grid, not the stacks).
set -u
RTG=$1
TP=$2
CASES=$3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0

# 1. the conversion against an independent one: the example's grid and one
# with equal runs in consecutive bays
printf '# a test grid\n0,1,1,3,3,0,2\n0,1,1,3,3,0,2\n0,1,1,2,3,0,2\n4,4,4,4,4,4,4\n0,0,0,0,0,0,0\n0,0,0,0,0,0,1\n' > "$T/g.csv"
for grid in "$(cd "$CASES" && pwd)/yard3d_block.csv" "$T/g.csv"; do
for variant in laden empty; do
    sets=(plan.block_file="$grid")
    [ $variant = empty ] && sets+=(plan.container_length=0 plan.container_width=0 plan.container_height=0)
    "$TP" stacks "$CASES/yard3d.ini" "${sets[@]}" > "$T/st_$variant.csv" || { echo "FAIL: test_plan stacks ($variant)"; exit 1; }
    python3 - "$grid" "$T/st_$variant.csv" $variant <<'PY' || fail=1
import csv, sys
grid = [[int(c) for c in l.split(',')] for l in open(sys.argv[1]) if l.strip() and not l.lstrip().startswith('#')]
got = [tuple(float(v) for v in r.values()) for r in csv.DictReader(open(sys.argv[2]))]
laden = sys.argv[3] == 'laden'
ox, oy, rp, bp, W, L, tier = 0.0, 0.0, 2.85, 6.5, 2.438, 6.058, 2.591   # yard3d.ini's block keys
shw = 1.219                                                             # spreader_half_width (default)
w = max(shw, W / 2 if laden else 0.0)
# smallest half extent of the footprint along X and Y at any yaw
mhx = min(w, L / 2) if laden else w
mhy = min(w, L / 2) if laden else 0.0
gx, gy = rp - W, bp - L
mx = gx <= 0 or gx < 2 * mhx
my = gy <= 0 or gy < 2 * mhy
# runs along X in each bay: (first row, last row, tiers)
runs = []
for b, line in enumerate(grid):
    r, out = 0, []
    while r < len(line):
        if line[r] == 0:
            r += 1
            continue
        e = r
        while mx and e + 1 < len(line) and line[e + 1] == line[r]:
            e += 1
        out.append((r, e, line[r]))
        r = e + 1
    runs.append(out)
# equal runs of consecutive bays: a dict from the run to its open rectangle
rects, live = [], {}
for b, out in enumerate(runs):
    nxt = {}
    for run in out:
        if my and run in live:
            rect = live[run]
            rect[3] = b
        else:
            rect = [run[0], run[1], b, b, run[2]]
            rects.append(rect)
        nxt[run] = rect
    live = nxt
r9 = lambda v: round(v * 1e9) / 1e9
want = sorted((r9(ox + a * rp - W / 2), r9(ox + e * rp + W / 2), r9(oy + b0 * bp - L / 2), r9(oy + b1 * bp + L / 2),
               r9(t * tier)) for a, e, b0, b1, t in rects)
bad = 0
if sorted(got) != want:
    print('FAIL (%s): stacks differ\n  planner: %s\n  python:  %s' % (sys.argv[3], sorted(got), want))
    bad = 1
for b, line in enumerate(grid):
    for r, t in enumerate(line):
        x, y = ox + r * rp, oy + b * bp
        hs = [h for (x0, x1, y0, y1, h) in got if x0 < x < x1 and y0 < y < y1]
        if (t == 0 and hs) or (t > 0 and (len(hs) != 1 or abs(hs[0] - t * tier) > 1e-9)):
            print('FAIL (%s): bay %d row %d (%d tiers) lies in stacks of heights %s' % (sys.argv[3], b, r, t, hs))
            bad = 1
print('%s (%s): %d cells, %d loaded -> %d stacks (merge along X %s, along Y %s)' %
      (sys.argv[1].split('/')[-1], sys.argv[3], sum(map(len, grid)), sum(1 for l in grid for t in l if t), len(got), mx, my))
sys.exit(bad)
PY
done
done
python3 - "$T/st_laden.csv" "$T/st_empty.csv" <<'PY' || fail=1
import csv, sys
span = lambda f: max(float(r['y_to']) - float(r['y_from']) for r in csv.DictReader(open(f)))
a, b = span(sys.argv[1]), span(sys.argv[2])
print('test grid: longest stack along Y: laden %.3f m, empty spreader %.3f m' % (a, b))
if not (a > 6.058 + 1e-9 and abs(b - 6.058) < 1e-9):
    print('FAIL: the laden stacks must merge bays, the empty spreader\'s not (its footprint fits in the gap)'); sys.exit(1)
PY

# 2. the grid of cases/block3d_stacks.csv (rows X = 0, 2.8, 5.6 m; bays Y = 0, 7.5, ..., 30 m)
printf '0,0,0\n0,1,1\n0,0,0\n0,0,0\n0,0,1\n' > "$T/b3.csv"
b3=(plan.stack_file= plan.block_file="$T/b3.csv" plan.block_row_pitch=2.8 plan.block_bay_pitch=7.5)
"$TP" stacks "$CASES/plan_block3d.ini" "${b3[@]}" > "$T/b3_st.csv" || { echo "FAIL: test_plan stacks b3"; exit 1; }
python3 - "$T/b3_st.csv" "$CASES/block3d_stacks.csv" <<'PY' || fail=1
import sys
rd = lambda f: sorted(tuple(float(v) for v in l.split(',')) for l in open(f)
                      if l.strip() and not l.startswith('#') and not l[0].isalpha())
a, b = rd(sys.argv[1]), rd(sys.argv[2])
print('block3d grid -> %s' % a)
if a != b: print('FAIL: the grid does not give block3d_stacks.csv: %s' % b); sys.exit(1)
PY
nice -n 5 "$RTG" plan "$CASES/plan_block3d.ini" "${b3[@]/#/--set=}" --out "$T/b3_grid.csv" 2>/dev/null &&
    nice -n 5 "$RTG" plan "$CASES/plan_block3d.ini" --out "$T/b3_file.csv" 2>/dev/null &&
    cmp -s "$T/b3_grid.csv" "$T/b3_file.csv" && echo "block3d grid: the plan is the stack file's, byte for byte" ||
    { echo "FAIL: the block3d grid does not plan as block3d_stacks.csv"; fail=1; }

# 3. bad input: exit 2 and where
expect_bad() { # name regex grid-text [extra --set]...
    local name=$1 re=$2 text=$3
    shift 3
    printf "$text" > "$T/bad.csv"
    "$RTG" plan "$CASES/yard3d.ini" --set plan.block_file="$T/bad.csv" "$@" --out "$T/bad_out.csv" 2> "$T/bad.err"
    local rc=$?
    if [ $rc -ne 2 ] || ! grep -Eq -- "$re" "$T/bad.err" || [ -e "$T/bad_out.csv" ]; then
        echo "FAIL: $name: exit $rc, stderr: $(cat "$T/bad.err")"
        fail=1
    else
        echo "ok: $name: $(cat "$T/bad.err")"
    fi
}
B="$T/bad.csv"
expect_bad fraction "$B:2:5: bay 2, row 3: '1.5' is not a tier count" '0,1,2\n0,1,1.5\n'
expect_bad negative "$B:1:3: bay 1, row 2: '-1' is not a tier count" '0,-1,2\n'
expect_bad empty_cell "$B:2:3: bay 2, row 2: empty cell" '0,1,2\n0,,2\n'
expect_bad short_bay "$B:2:4: bay 2 has 2 rows where bay 1 has 3" '0,1,2\n0,1\n'
expect_bad long_bay "$B:2:7: bay 2 has more rows than bay 1" '0,1,2\n0,1,2,3\n'
expect_bad header "$B:1:1: bay 1, row 1: 'row0' is not a tier count.*no header" 'row0,row1\n0,1\n'
expect_bad blank "$B:2:1: blank line inside the grid" '0,1\n\n0,1\n'
expect_bad too_high "$B:1:3: bay 1, row 2: 100 tiers" '0,100\n'
expect_bad none "$B: no bays" '# nothing\n'
expect_bad too_many "more than 32 stacks" "$(python3 -c "print('\\\\n'.join(','.join(str(1 + (r + b) % 2) for r in range(7)) for b in range(10)))")\n"
grep -v '^block_row_pitch' "$CASES/yard3d.ini" > "$T/nopitch.ini"
"$RTG" plan "$T/nopitch.ini" --set plan.block_file="$CASES/yard3d_block.csv" --out /dev/null 2> "$T/np.err"
rc=$?
if [ $rc -eq 2 ] && grep -q "block_row_pitch: block_file needs it" "$T/np.err"; then echo "ok: no_pitch: $(cat "$T/np.err")"
else echo "FAIL: no_pitch: exit $rc, $(cat "$T/np.err")"; fail=1; fi
expect_bad overlap "block_bay_pitch: must be at least block_container_length" '0,1\n' --set plan.block_bay_pitch=6
expect_bad without_file "yard3d.ini:[0-9]+: \[plan\] block_origin_x: only with \[plan\] block_file" '0,1\n' --set plan.block_file= --set plan.block_tier_height=2.9
expect_bad missing_file "cannot open block file" '0\n' --set plan.block_file="$T/none.csv"

# 4. a move over the grid, re-flown by rtg simulate of its replay
nice -n 5 "$RTG" plan "$CASES/yard3d.ini" --out /dev/null --json "$T/p.json" --case-out "$T/replay.ini" 2> "$T/err.txt"
rc=$?
cat "$T/err.txt"
[ $rc -eq 0 ] || { echo "FAIL: rtg plan yard3d.ini exit $rc"; exit 1; }
nice -n 5 "$RTG" simulate "$T/replay.ini" --set sim.dt_out=0.01 --out "$T/sim.csv" || { echo "FAIL: simulate"; exit 1; }
python3 - "$T/sim.csv" "$CASES/yard3d_block.csv" <<'PY' || fail=1
import csv, math, sys
H, W, L, margin = 2.591, 2.438, 6.058, 0.3        # yard3d.ini's container and stack_margin
rp, bp, tier = 2.85, 6.5, 2.591                  # its block keys (origin 0, 0)
grid = [[int(c) for c in l.split(',')] for l in open(sys.argv[2]) if l.strip() and not l.lstrip().startswith('#')]
cells = [(r * rp - W / 2, r * rp + W / 2, b * bp - L / 2, b * bp + L / 2, t * tier)
         for b, line in enumerate(grid) for r, t in enumerate(line) if t > 0]
worst, where, n = math.inf, None, 0
for row in csv.DictReader(open(sys.argv[1])):
    psi = float(row['theta_v']) + float(row['theta_s'])
    hx = 0.5 * W * abs(math.cos(psi)) + 0.5 * L * abs(math.sin(psi))
    hy = 0.5 * W * abs(math.sin(psi)) + 0.5 * L * abs(math.cos(psi))
    xs, ys, zs = float(row['x_s']), float(row['y_s']), float(row['z_s'])
    for (x0, x1, y0, y1, h) in cells:
        if xs + hx > x0 and xs - hx < x1 and ys + hy > y0 and ys - hy < y1:
            n += 1
            if zs - H - h < worst:
                worst, where = zs - H - h, (row['t'], x0, y0)
print('re-flight over the grid: %d sample-cell overlaps, worst clearance %.4f m (t = %s s, cell at x %.3f, y %.3f)'
      % (n, worst, *where))
bad = 0
if not worst >= margin - 1e-3: print('FAIL: clearance below stack_margin - 1 mm'); bad = 1
if n == 0: print('FAIL: the move never passes over a loaded cell'); bad = 1
sys.exit(bad)
PY
[ $fail -eq 0 ] && echo "plan_block_grid: all checks passed"
exit $fail
