#!/usr/bin/env bash
# rtg bench on a short D0 list: the CSV has one row per D0 with finite
# values, T_rigid <= T_opt, touch-down speeds for every controller flown;
# with gnuplot the plot files are written and non-empty; without it (PATH
# emptied) a clear message, exit status 1 (plots asked for, not drawn), table and CSV complete.
#   bench_check.sh RTG
set -u
rtg=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
pass=0
"$rtg" bench --d0 3,12 --out "$tmp/bench.csv" --plot "$tmp/plots" >"$tmp/table" 2>"$tmp/err"
rc=$?
cat "$tmp/table"
[ "$rc" -eq 0 ] || { echo "FAIL bench exit status $rc: $(cat "$tmp/err")"; fail=$((fail + 1)); }
rows=$(($(wc -l < "$tmp/bench.csv") - 1))
[ "$rows" -eq 2 ] && pass=$((pass + 1)) || { echo "FAIL $rows rows, expected 2"; fail=$((fail + 1)); }
tuned=0
grep -q "^rtg bench:.*, tuned controller " "$tmp/table" && tuned=1
awk -F, -v tuned=$tuned 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
    function finite(x) { return x != "nan" && x != "inf" && x != "-inf" && x != "" }
    {
        need = "d0 T_rigid T_opt T_thesis eps_thesis v_land_thesis u_land_thesis"
        if (tuned) need = need " T_tuned eps_tuned track_dev_tuned v_land_tuned u_land_tuned"
        n = split(need, names, " ")
        for (k = 1; k <= n; k++) if (!finite($(col[names[k]]))) { printf "FAIL d0 %s: %s is %s\n", $1, names[k], $(col[names[k]]); bad++ }
        if ($(col["T_rigid"]) > $(col["T_opt"]) + 1e-9) { printf "FAIL d0 %s: T_rigid %s > T_opt %s\n", $1, $(col["T_rigid"]), $(col["T_opt"]); bad++ }
    }
    END { exit bad > 0 }' "$tmp/bench.csv" && pass=$((pass + 1)) || fail=$((fail + 1))
if command -v gnuplot >/dev/null 2>&1; then
    for f in landing_time misalignment path_short path_long speeds_short speeds_long; do
        if [ -s "$tmp/plots/$f.png" ]; then pass=$((pass + 1)); else echo "FAIL plot $f.png missing or empty"; fail=$((fail + 1)); fi
    done
fi
mkdir "$tmp/empty"
PATH="$tmp/empty" "$rtg" bench --d0 3 --no-tuned --out "$tmp/b2.csv" --plot "$tmp/p2" >/dev/null 2>"$tmp/err2"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "gnuplot is not installed" "$tmp/err2" && [ -s "$tmp/b2.csv" ]; then
    echo "ok   without gnuplot: $(grep gnuplot "$tmp/err2")"; pass=$((pass + 1))
else
    echo "FAIL without gnuplot: exit $rc, $(cat "$tmp/err2")"; fail=$((fail + 1))
fi
echo "bench_check: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
