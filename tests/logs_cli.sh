#!/bin/bash
# logs_cli.sh RTG TEST_LOGS DIR: crane logs through the command line.
# - the known run's log (test_logs replay writes DIR/log.csv) fitted from
#   t = 112 s (the trolley and hoist at rest): exit 0, x_s residual RMS after
#   the fit within 1.3 x the stated nominal noise sqrt(q^2/12 + sigma^2) = 15.3 mm (this log's
#   actual x_s floor over the fitted samples is 18.8 mm: test_logs fit checks against it) and below the residual before;
#   the fitted case replays (rtg simulate exit 0)
# - bad logs give exit 2 and a message naming the problem: too short, a
#   gap, a constant spreader column, a profile for a coordinate the log drives
set -u
RTG=$1; TL=$2; D=$3
mkdir -p "$D"
fail=0; n=0
check() { n=$((n+1)); if ! eval "$1"; then echo "FAIL: $2"; fail=$((fail+1)); fi; }
"$TL" replay "$D" > /dev/null
N=0.0153
printf '[inputs]\nclip = true\nnoise_x_s = %s\nnoise_z_s = %s\n' $N $N > "$D/fitcase.ini"
"$RTG" fit "$D/fitcase.ini" "$D/log.csv" --from 112 --out "$D/fitted.ini" --json "$D/fit.json" > "$D/fit.txt" 2>&1
rc=$?
cat "$D/fit.txt"
check '[ $rc -eq 0 ]' "rtg fit exit $rc"
after=$(awk '$1 == "x_s" && NF == 4 {print $3}' "$D/fit.txt")
before=$(awk '$1 == "x_s" && NF == 4 {print $2}' "$D/fit.txt")
check 'awk -v a="$after" -v n=$N "BEGIN{exit !(a < 1.3 * n)}"' "x_s residual after the fit $after above 1.3 x the stated noise $N"
check 'awk -v a="$after" -v b="$before" "BEGIN{exit !(a < b)}"' "x_s residual did not fall ($before -> $after)"
"$RTG" simulate "$D/fitted.ini" > /dev/null 2>&1
check '[ $? -eq 0 ]' "the fitted case does not replay"
# bad logs
head -6 "$D/log.csv" > "$D/short.csv"
awk -F, 'NR == 1 || $1 < 105 || $1 > 110' "$D/log.csv" > "$D/gap.csv"
awk -F, 'BEGIN{OFS=","} NR > 1 {$4 = "1.000"} {print}' "$D/log.csv" > "$D/const.csv"
for b in short:"at least 8 samples" gap:"a gap of" const:"constant"; do
  f=${b%%:*}; want=${b#*:}
  msg=$("$RTG" fit "$D/fitcase.ini" "$D/$f.csv" 2>&1 >/dev/null); rc=$?
  echo "$f: exit $rc: $msg"
  check '[ $rc -eq 2 ]' "$f log: exit $rc"
  check 'grep -q "$want" <<< "$msg"' "$f log: message lacks '$want'"
done
printf '[inputs]\nfile = log.csv\nx_T = 0.1 for 1\n' > "$D/conflict.ini"
msg=$("$RTG" simulate "$D/conflict.ini" 2>&1 >/dev/null); rc=$?
echo "conflict: exit $rc: $msg"
check '[ $rc -eq 2 ]' "profile + file for x_T: exit $rc"
check 'grep -q "also drives" <<< "$msg"' "profile + file: message"
echo "$((n-fail)) passed, $fail failed"
[ $fail -eq 0 ]
