#!/usr/bin/env bash
# Outputs never destroy what they replace, and bad output paths cost nothing
# (issue 15). Each check reproduces one way outputs went wrong:
#   devices and FIFOs written in place (never replaced by a regular file),
#   symbolic links followed (the link stays, its target is replaced),
#   '-' is standard output, write errors on standard output are exit 1,
#   an output that is also an input (or another output) is refused before
#   the job, a bad output path is found before the job, a 254-byte name works.
#   outputs.sh RTG CASES_DIR
set -u
rtg=$1
cases=$2
case=$cases/ch7.ini
fast=(--set plan.segments=10 --set move.d0=3)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
ko() { echo "FAIL $1"; fail=$((fail + 1)); }
short=(--set sim.t_end=2)

# --- devices, FIFOs, symbolic links, '-' --------------------------------
if mknod "$tmp/null" c 1 3 2>/dev/null; then
    "$rtg" simulate "$case" "${short[@]}" --out "$tmp/null" 2>"$tmp/err"
    rc=$?
    if [ "$rc" -eq 0 ] && [ -c "$tmp/null" ]; then ok "a character device (a copy of /dev/null) is written in place and stays a device"
    else ko "character device: exit $rc, $(ls -l "$tmp/null") $(cat "$tmp/err")"; fi
    rm -f "$tmp/null"
else
    echo "skip character device (mknod not permitted)"
fi
"$rtg" plan "$case" "${fast[@]}" --json /dev/stdout --out "$tmp/p.csv" >"$tmp/stdout.json" 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 0 ] && grep -q '"status": "optimal"' "$tmp/stdout.json"; then ok "--json /dev/stdout goes to standard output"
else ko "--json /dev/stdout: exit $rc $(cat "$tmp/err")"; fi
mkfifo "$tmp/fifo"
cat "$tmp/fifo" > "$tmp/from_fifo" &
reader=$!
"$rtg" simulate "$case" "${short[@]}" --out "$tmp/fifo" 2>"$tmp/err"
rc=$?
wait "$reader"
if [ "$rc" -eq 0 ] && [ -p "$tmp/fifo" ] && [ "$(head -c 2 "$tmp/from_fifo")" = "t," ] &&
   [ "$(wc -l < "$tmp/from_fifo")" -eq 42 ]; then ok "a FIFO is written in place (41 rows + header read from it) and stays a FIFO"
else ko "FIFO: exit $rc, $(ls -l "$tmp/fifo") $(cat "$tmp/err")"; fi
echo "previous" > "$tmp/target.csv"
ln -s target.csv "$tmp/link.csv"
"$rtg" simulate "$case" "${short[@]}" --out "$tmp/link.csv" 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 0 ] && [ -L "$tmp/link.csv" ] && [ "$(wc -l < "$tmp/target.csv")" -eq 42 ]; then ok "a symbolic link stays a link, its target gets the CSV"
else ko "symlink: exit $rc, $(ls -l "$tmp") $(cat "$tmp/err")"; fi
ln -s new_target.csv "$tmp/dangling.csv"
"$rtg" simulate "$case" "${short[@]}" --out "$tmp/dangling.csv" 2>"$tmp/err"
if [ -L "$tmp/dangling.csv" ] && [ "$(wc -l < "$tmp/new_target.csv" 2>/dev/null)" = 42 ]; then ok "a dangling link: its target is created"
else ko "dangling link: $(ls -l "$tmp") $(cat "$tmp/err")"; fi
"$rtg" simulate "$case" "${short[@]}" --out - > "$tmp/dash.csv" 2>"$tmp/err"
if [ "$(wc -l < "$tmp/dash.csv")" -eq 42 ] && [ ! -e ./- ]; then ok "--out - is standard output"
else ko "--out -: $(cat "$tmp/err")"; fi
long=$(printf 'x%.0s' $(seq 1 250)).csv
"$rtg" simulate "$case" "${short[@]}" --out "$tmp/$long" 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 0 ] && [ "$(wc -l < "$tmp/$long")" -eq 42 ] && [ "$(ls "$tmp" | grep -c tmp)" -eq 0 ]; then ok "a 254-byte output name (the temporary name is cut to fit)"
else ko "254-byte name: exit $rc $(cat "$tmp/err")"; fi

# --- write errors on standard output: exit 1 with a message --------------
for cmd in "simulate $case" "plan $case ${fast[*]}" "help" "help plan" "geomext --theta-deg 20 --r 1 --l 8 --alpha-deg 30" \
           "batch $(dirname "$0")/data/moves2.csv $case --set plan.segments=10 -j 1"; do
    # shellcheck disable=SC2086
    "$rtg" $cmd > /dev/full 2>"$tmp/err"
    rc=$?
    if [ "$rc" -eq 1 ] && grep -q "standard output: write failed: No space left on device" "$tmp/err"; then ok "rtg $cmd > /dev/full: exit 1, says so"
    else ko "rtg $cmd > /dev/full: exit $rc, $(cat "$tmp/err")"; fi
done

# --- an output that is also an input, or another output ------------------
refused() { # name file_that_must_stay command...
    local name=$1 keep=$2
    shift 2
    cp "$keep" "$tmp/keep"
    "$@" >/dev/null 2>"$tmp/err"
    local rc=$?
    if [ "$rc" -eq 2 ] && cmp -s "$keep" "$tmp/keep" && grep -q -e "also an input" -e "also another output" -e "standard output is already" "$tmp/err"; then
        ok "$name: exit 2, $(cat "$tmp/err")"
    else
        ko "$name: exit $rc, $(cat "$tmp/err")"
    fi
}
cp "$case" "$tmp/my.ini"
refused "simulate my.ini --out my.ini" "$tmp/my.ini" "$rtg" simulate "$tmp/my.ini" --out "$tmp/my.ini"
refused "simulate my.ini --out ./link-to-my.ini" "$tmp/my.ini" bash -c "ln -sf my.ini '$tmp/l.ini' && '$rtg' simulate '$tmp/my.ini' --out '$tmp/l.ini'"
refused "plan --case-out CASE" "$tmp/my.ini" "$rtg" plan "$tmp/my.ini" --case-out "$tmp/my.ini"
echo '{"old": 1}' > "$tmp/x.json"
refused "plan --json X --out X" "$tmp/x.json" "$rtg" plan "$tmp/my.ini" --json "$tmp/x.json" --out "$tmp/x.json"
refused "plan --json - (the CSV is on standard output)" "$tmp/my.ini" "$rtg" plan "$tmp/my.ini" --json -
cp "$(dirname "$0")/data/moves2.csv" "$tmp/moves.csv"
refused "batch moves.csv --out moves.csv" "$tmp/moves.csv" "$rtg" batch "$tmp/moves.csv" "$case" --out "$tmp/moves.csv"
printf 't,x_T\n' > "$tmp/motion.csv"
for i in $(seq 0 20); do echo "$i,0" >> "$tmp/motion.csv"; done
printf '[inputs]\nfile = motion.csv\n[sim]\nt_end = 5\n' > "$tmp/motion.ini"
refused "simulate --out MOTION.csv" "$tmp/motion.csv" "$rtg" simulate "$tmp/motion.ini" --out "$tmp/motion.csv"
printf '0,1,0\n' > "$tmp/stacks.csv"
refused "plan --out STACK_FILE" "$tmp/stacks.csv" "$rtg" plan "$tmp/my.ini" --set plan.stack_file="$tmp/stacks.csv" --out "$tmp/stacks.csv"

# --- a bad output path is found before the job ----------------------------
start=$(date +%s)
"$rtg" batch "$(dirname "$0")/data/moves12.csv" "$case" --out "$tmp/nodir/x.csv" >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 2 ] && ! grep -q "optimal" "$tmp/err" && [ $(( $(date +%s) - start )) -lt 5 ]; then ok "batch --out nodir/x.csv: exit 2 before any move is planned"
else ko "batch --out nodir/x.csv: exit $rc, $(cat "$tmp/err")"; fi
rm -f "$tmp"/p.json "$tmp"/p.csv
"$rtg" plan "$case" --case-out "$tmp/nodir/x.ini" --json "$tmp/p.json" --out "$tmp/p.csv" >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 2 ] && [ ! -e "$tmp/p.json" ] && [ ! -e "$tmp/p.csv" ] && ! grep -q "optimal" "$tmp/err" &&
   [ -z "$(ls "$tmp" | grep '\.tmp\.')" ]; then ok "plan --case-out nodir/x.ini: exit 2 before planning, nothing written"
else ko "plan --case-out nodir/x.ini: exit $rc, $(ls "$tmp") $(cat "$tmp/err")"; fi

# --- [plan] ipopt -----------------------------------------------------------
echo "precious" > "$tmp/victim"
"$rtg" plan "$case" "${fast[@]}" --set "plan.ipopt=output_file=$tmp/victim" --out "$tmp/p.csv" >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 2 ] && [ "$(cat "$tmp/victim")" = precious ] && grep -q "not allowed" "$tmp/err"; then ok "ipopt output_file refused, the file untouched"
else ko "ipopt output_file: exit $rc, $(cat "$tmp/err")"; fi
"$rtg" plan "$case" "${fast[@]}" --set "plan.ipopt=tol" --out "$tmp/p.csv" >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 2 ] && grep -q "expected name=value" "$tmp/err"; then ok "ipopt token without '=' refused: $(cat "$tmp/err")"
else ko "ipopt 'tol': exit $rc, $(cat "$tmp/err")"; fi
"$rtg" plan "$case" "${fast[@]}" --set "plan.ipopt=tol=1, max_iter=400" --out "$tmp/p.csv" >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -le 1 ] && ! grep -qi "rejects" "$tmp/err"; then ok "ipopt tol=1 (a number option given as 1) is passed as a number (exit $rc)"
else ko "ipopt tol=1: exit $rc, $(cat "$tmp/err")"; fi
for bad in "mu_strategy=fast" "max_iter=1.5" "tol=-1" "no_such_option=1" "option_file_name=x"; do
    "$rtg" plan "$case" "${fast[@]}" --set "plan.ipopt=$bad" --out "$tmp/p.csv" >"$tmp/out" 2>"$tmp/err"
    rc=$?
    if [ "$rc" -eq 2 ] && [ ! -s "$tmp/out" ] && grep -q -- "--set plan.ipopt:" "$tmp/err"; then ok "ipopt $bad refused at spec time: $(cat "$tmp/err")"
    else ko "ipopt $bad: exit $rc, $(cat "$tmp/err") $(head -c 200 "$tmp/out")"; fi
done
"$rtg" plan "$case" "${fast[@]}" --set plan.print_level=5 >"$tmp/out" 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 2 ] && [ ! -s "$tmp/out" ] && grep -q "print_level" "$tmp/err"; then ok "print_level 5 with the CSV on standard output refused"
else ko "print_level 5 on stdout: exit $rc, $(cat "$tmp/err")"; fi
"$rtg" plan "$case" "${fast[@]}" --set plan.print_level=5 --out "$tmp/p5.csv" >/dev/null 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 0 ] && [ "$(head -c 2 "$tmp/p5.csv")" = "t," ] && ! grep -q -i ipopt "$tmp/p5.csv"; then ok "print_level 5 with --out FILE: a clean CSV"
else ko "print_level 5 --out: exit $rc, $(cat "$tmp/err")"; fi

# --- the start from move.d0 and from initial.x_T agree -------------------
"$rtg" plan "$case" --set plan.segments=10 --set move.d0=17.1 --json "$tmp/a.json" --out "$tmp/a.csv" 2>"$tmp/err_a"
ra=$?
"$rtg" plan "$case" --set plan.segments=10 --set initial.x_T=9.1 --json "$tmp/b.json" --out "$tmp/b.csv" 2>"$tmp/err_b"
rb=$?
ta=$(sed -n 's/.*"T": \([0-9.e+-]*\).*/\1/p' "$tmp/a.json")
tb=$(sed -n 's/.*"T": \([0-9.e+-]*\).*/\1/p' "$tmp/b.json")
if [ "$ra" -eq 0 ] && [ "$rb" -eq 0 ] && [ -n "$ta" ] && [ "$ta" = "$tb" ]; then ok "move.d0=17.1 and initial.x_T=9.1 (the same start, the range end) plan alike: T = $ta s"
else ko "d0=17.1 exit $ra T=$ta ($(cat "$tmp/err_a")), x_T=9.1 exit $rb T=$tb"; fi

# --- a stray ./ipopt.opt is named (Ipopt 3.11 reads it, its options win) -
mkdir "$tmp/wd"
echo "max_iter 1" > "$tmp/wd/ipopt.opt"
( cd "$tmp/wd" && "$rtg" plan "$case" "${fast[@]}" --json "$tmp/wd/o.json" ) 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 1 ] && grep -q "ipopt.opt" "$tmp/err" && grep -q "after 1 iterations" "$tmp/err"; then ok "./ipopt.opt (max_iter 1) makes the plan fail, and stderr names the file"
else ko "ipopt.opt: exit $rc, $(cat "$tmp/err")"; fi
( cd "$tmp" && "$rtg" plan "$case" "${fast[@]}" --json "$tmp/o2.json" ) 2>"$tmp/err"
rc=$?
if [ "$rc" -eq 0 ] && ! grep -q "ipopt.opt" "$tmp/err"; then ok "without ./ipopt.opt no note"
else ko "note without the file: $(cat "$tmp/err")"; fi

echo "outputs: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
