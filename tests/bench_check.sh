#!/usr/bin/env bash
# rtg bench on a short D0 list (3 m: hoist-limited; 12 m: trolley-limited),
# with the tuned controller, the plots, and known answers:
#   - one CSV row per D0, every value finite (the tuned controller's too);
#   - T_rigid equals the closed-form bang-coast-bang bound computed here
#     (trolley over D0 at 0.25 m/s^2, 0.87 m/s; hoist over 6 m at 0.1 m/s^2,
#     0.452 m/s: the chapter-7 case's limits), to 1e-9 relative;
#   - T_opt against what is known about it: where the answer file
#     (tests/answers/ch7_topt.csv, from tests/answers/ch7_topt.py) has the D0,
#     T_ans (1 - 1e-4) <= T_opt <= T_ans (1 + 2e-3); otherwise, for a
#     hoist-limited move (D0 <= 10 m), T_rigid (1 - 1e-9) <= T_opt <=
#     T_rigid (1 + 5e-4); any other D0 has no known answer and fails;
#   - the tuned controller on the nominal plant (issue 16): |eps| <= 5 mm,
#     T_land <= 1.02 T_opt (the plan is the time optimum), tracking
#     deviation <= 1 mm;
#   - over the check plants (cases/plants/check.list: trolley 10% strong,
#     hoist 10% weak, 10 mm camera noise, a cable reading 0.1 m short, the
#     issue's combination of small errors; none trained on) at D0 = 3, 12 m:
#     every flight landed, the tuned controller's worst |eps| <= 22.6 mm
#     (21.47 mm measured when cases/tuned.fll was made, + 5%: the controller
#     tuned with the damping re-plan, combined_mild at 3 m; looser than the
#     21.1 of the controller before, 20.10 mm; before it 19.11 mm; the issue's
#     figure is 25 mm; 19.8 mm for the controller before the re-tuning after
#     the touch-down braking curve, 17.1 mm before issue 13's simulation
#     speed-up) and worst T_land / T_opt <= 1.05;
#   - the six plot files written and non-empty;
#   - without gnuplot (PATH emptied) a clear message, exit status 1 (plots
#     asked for, not drawn), table and CSV complete.
# What it checks must be there: a missing tuned controller file, answer file
# or gnuplot is a failure, not a skip.
#   bench_check.sh RTG ANSWERS.csv TUNED.fll
set -u
rtg=$1
answers=${2:-}
fis=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
pass=0
ok() { echo "ok   $*"; pass=$((pass + 1)); }
bad() { echo "FAIL $*"; fail=$((fail + 1)); }
[ -n "$answers" ] && [ -r "$answers" ] || bad "answer file '$answers' missing (usage: bench_check.sh RTG ANSWERS.csv TUNED.fll)"
[ -n "$fis" ] && [ -r "$fis" ] || bad "tuned controller '$fis' missing"
command -v gnuplot >/dev/null 2>&1 || bad "gnuplot is not installed: the plots cannot be checked"
d0s=3,12
"$rtg" bench --d0 $d0s ${fis:+--fis "$fis"} --out "$tmp/bench.csv" --plot "$tmp/plots" >"$tmp/table" 2>"$tmp/err"
rc=$?
cat "$tmp/table"
[ "$rc" -eq 0 ] && ok "bench exit status 0" || bad "bench exit status $rc: $(cat "$tmp/err")"
grep -q "^rtg bench:.*, tuned controller " "$tmp/table" && ok "tuned controller flown" || bad "the table names no tuned controller"
rows=0
[ -s "$tmp/bench.csv" ] && rows=$(($(wc -l < "$tmp/bench.csv") - 1))
[ "$rows" -eq 2 ] && ok "2 rows" || bad "$rows rows, expected 2"
awk -F, -v answers="${answers:-/nonexistent}" '
    BEGIN {
        while ((getline line < answers) > 0) {
            if (line ~ /^#/) continue
            split(line, f, ",")
            if (f[1] ~ /^[0-9.]+$/ && f[2] ~ /^[0-9.]+$/) ans[f[1] + 0] = f[2] + 0
        }
    }
    function finite(x) { return x != "nan" && x != "inf" && x != "-inf" && x != "" }
    function bcb(d, a, v) { d = d < 0 ? -d : d; return (d <= v * v / a) ? 2 * sqrt(d / a) : d / v + v / a }
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    {
        need = "d0 T_rigid T_opt T_thesis eps_thesis v_land_thesis u_land_thesis T_tuned eps_tuned track_dev_tuned v_land_tuned u_land_tuned"
        n = split(need, names, " ")
        for (k = 1; k <= n; k++) if (!(names[k] in col) || !finite($(col[names[k]]))) { printf "FAIL d0 %s: %s is %s\n", $1, names[k], $(col[names[k]]); bad++ }
        d0 = $(col["d0"]) + 0; Tr = $(col["T_rigid"]) + 0; T = $(col["T_opt"]) + 0
        tr = bcb(d0, 0.25, 0.87); th = bcb(6, 0.1, 0.452); Tc = tr > th ? tr : th
        if (Tr < Tc * (1 - 1e-9) || Tr > Tc * (1 + 1e-9)) { printf "FAIL d0 %g: T_rigid %.10g, closed form %.10g\n", d0, Tr, Tc; bad++ }
        else printf "ok   d0 %g: T_rigid %.10g = closed form %.10g\n", d0, Tr, Tc
        if (d0 in ans) {
            rel = T / ans[d0] - 1
            if (rel < -1e-4 || rel > 2e-3) { printf "FAIL d0 %g: T_opt %.10g vs answer %.10g: %+.3e outside [-1e-4, +2e-3]\n", d0, T, ans[d0], rel; bad++ }
            else printf "ok   d0 %g: T_opt %.10g vs answer %.10g: %+.3e\n", d0, T, ans[d0], rel
        } else if (d0 <= 10 && th > tr) {
            rel = T / Tc - 1
            if (rel < -1e-9 || rel > 5e-4) { printf "FAIL d0 %g: T_opt %.10g vs rigid bound %.10g: %+.3e outside [-1e-9, +5e-4]\n", d0, T, Tc, rel; bad++ }
            else printf "ok   d0 %g: T_opt %.10g vs rigid bound %.10g: %+.3e\n", d0, T, Tc, rel
        } else { printf "FAIL d0 %g: no known answer for T_opt (not hoist-limited, not in %s)\n", d0, answers; bad++ }
    }
    END { exit bad > 0 || NR < 2 }' "$tmp/bench.csv" 2>/dev/null && pass=$((pass + 1)) || fail=$((fail + 1))
# the tuned controller on the nominal plant: the issue's figures
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    {
        d0 = $(col["d0"]) + 0; T = $(col["T_opt"]) + 0; Tt = $(col["T_tuned"]) + 0
        e = $(col["eps_tuned"]) * 1e3; dev = $(col["track_dev_tuned"]) * 1e3; ae = e < 0 ? -e : e
        if (ae > 5 || Tt > 1.02 * T || dev > 1) { printf "FAIL d0 %g nominal: |eps| %.3f mm (<= 5), T_land/T_opt %.4f (<= 1.02), dev %.3f mm (<= 1)\n", d0, ae, Tt / T, dev; bad++ }
        else printf "ok   d0 %g nominal: |eps| %.3f mm, T_land/T_opt %.4f, dev %.3f mm\n", d0, ae, Tt / T, dev
    }
    END { exit bad > 0 || NR < 2 }' "$tmp/bench.csv" && pass=$((pass + 1)) || fail=$((fail + 1))
# over the check plants (none trained on): the tuned controller's worst figures
checklist=$(dirname "$0")/../cases/plants/check.list
eps_check=22.6
"$rtg" bench --d0 $d0s ${fis:+--fis "$fis"} --plants "$checklist" --out "$tmp/rob.csv" >"$tmp/rtable" 2>"$tmp/rerr"
rc=$?
cat "$tmp/rtable"
[ "$rc" -eq 0 ] && ok "bench --plants exit status 0" || bad "bench --plants exit status $rc: $(cat "$tmp/rerr")"
awk -F, -v lim="$eps_check" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    {
        d0 = $(col["d0"]) + 0; we = $(col["worst_eps_tuned"]) * 1e3; wr = $(col["worst_trel_tuned"]) + 0; m = $(col["misses_tuned"]) + 0
        if (!(we <= lim) || !(wr <= 1.05) || m != 0) { printf "FAIL d0 %g check plants: worst |eps| %.2f mm (<= %g), worst T_land/T_opt %.4f (<= 1.05), %d not landed\n", d0, we, lim, wr, m; bad++ }
        else printf "ok   d0 %g check plants: worst |eps| %.2f mm (<= %g), worst T_land/T_opt %.4f (<= 1.05)\n", d0, we, lim, wr
    }
    END { exit bad > 0 || NR < 2 }' "$tmp/rob.csv" && pass=$((pass + 1)) || fail=$((fail + 1))
for f in landing_time misalignment path_short path_long speeds_short speeds_long; do
    [ -s "$tmp/plots/$f.png" ] && ok "plot $f.png" || bad "plot $f.png missing or empty"
done
mkdir "$tmp/empty"
PATH="$tmp/empty" "$rtg" bench --d0 3 --no-tuned --out "$tmp/b2.csv" --plot "$tmp/p2" >/dev/null 2>"$tmp/err2"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "gnuplot is not installed" "$tmp/err2" && [ -s "$tmp/b2.csv" ]; then
    ok "without gnuplot: $(grep gnuplot "$tmp/err2")"
else
    bad "without gnuplot: exit $rc, $(cat "$tmp/err2")"
fi
echo "bench_check: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
