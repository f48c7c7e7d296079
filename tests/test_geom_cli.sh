#!/bin/sh
# rtg geomext: the JSON keys of ../shared/interfaces.md, exit status 2 with the
# flag named for bad values, atomic --json output.
# usage: test_geom_cli.sh RTG TMPDIR
RTG=$1
TMP=$2
rm -rf "$TMP" && mkdir -p "$TMP" || exit 1
fail=0
bad() { echo "FAIL: $*"; fail=1; }

# 1. the worked example to stdout, with every contract key
out=$("$RTG" geomext --theta-deg -23 --r 3 --l 10 --alpha-deg 45) || bad "example exit $?"
for k in e_a delta_b extensions h_t h_rot_exact h_rot_quadratic F_geom_N; do
  echo "$out" | grep -q "\"$k\":" || bad "key $k missing"
done
echo "$out" | grep -q '"delta_b": 0.00337' || bad "delta_b of the worked example: $(echo "$out" | grep delta_b)"

# 2. bad values: exit 2, message naming the flag
expect2() {
  flag=$1; shift
  msg=$("$RTG" geomext "$@" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] || bad "'$*' exit $rc, want 2"
  echo "$msg" | grep -q -- "$flag" || bad "'$*' message does not name $flag: $msg"
}
expect2 --theta-deg --theta-deg abc --r 1 --l 10 --alpha-deg 45
expect2 --r --theta-deg 10 --r -1 --l 10 --alpha-deg 45
expect2 --r --theta-deg 10 --r 1x --l 10 --alpha-deg 45
expect2 --l --theta-deg 10 --r 1 --l 3.7 --alpha-deg 45
expect2 --l --theta-deg 10 --r 1 --alpha-deg 45
expect2 --alpha-deg --theta-deg 10 --r 1 --l 10 --alpha-deg nan
expect2 --theta-deg --theta-deg 120 --r 1 --l 10 --alpha-deg 45
expect2 --width --theta-deg 10 --r 1 --l 10 --alpha-deg 45 --width 0
expect2 --bogus --theta-deg 10 --r 1 --l 10 --alpha-deg 45 --bogus 3

# 3. --json writes the same object atomically, nothing left beside it
"$RTG" geomext --theta-deg=-23 --r=3 --l=10 --alpha-deg=45 --json "$TMP/g.json" || bad "--json exit $?"
[ "$(cat "$TMP/g.json")" = "$out" ] || bad "--json content differs from stdout"
[ "$(ls "$TMP" | wc -l)" -eq 1 ] || bad "files left beside the output: $(ls "$TMP")"
# a failing run leaves the old result alone
"$RTG" geomext --theta-deg 10 --r 1 --l 3 --alpha-deg 45 --json "$TMP/g.json" 2>/dev/null
[ "$(cat "$TMP/g.json")" = "$out" ] || bad "a failed run changed the output"
"$RTG" geomext --theta-deg 10 --r 1 --l 10 --alpha-deg 45 --json "$TMP/nodir/g.json" 2>/dev/null
[ $? -eq 2 ] || bad "unwritable --json: want exit 2"

[ $fail -eq 0 ] && echo ok
exit $fail
