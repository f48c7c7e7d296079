#!/usr/bin/env bash
# bench/figures.sh BUILD_DIR OUT_DIR: runs every README command whose figures
# depend on the shipped controller (cases/tuned.fll) or the planner's
# numerics, one output file each in OUT_DIR, so that a change that moves
# them (a re-tuning, any change of the 2D plan or flight numerics) can
# regenerate the README's tables from one run. It does not re-tune: that is
#   rtg tune cases/tune_ch7.ini -j 2 --seed 1 --out cases/tuned.fll --json report.json
# Run from the source directory; takes about 5 minutes on 2 cores.
set -u
b=${1:?usage: bench/figures.sh BUILD_DIR OUT_DIR}
out=${2:?usage: bench/figures.sh BUILD_DIR OUT_DIR}
mkdir -p "$out"
run() {
    local name=$1
    shift
    echo "== $name: $*" >&2
    { echo "\$ $*"; "$@" 2>&1; echo "(exit $?)"; } > "$out/$name.txt"
}
rtg=$b/cli/rtg
run bench_main "$rtg" bench --out "$out/bench.csv" --plot "$out/plots"
run bench_robust "$rtg" bench --d0 3,12 --plants cases/plants/robust.list --out "$out/robust.csv"
run bench_family "$rtg" bench --d0 3,12 --plants cases/plants/family.list --out "$out/family.csv"
run track_family "$b/tuner/rtg_track_family" cases/ch7.ini cases/tuned.fll cases/plants/family.list 3,12 -j 2
# random combinations of the family's effects (cases/plants/gen_mix.py 24 1), four D0
run track_mix "$b/tuner/rtg_track_family" cases/ch7.ini cases/tuned.fll cases/plants/mix.list 3,7,12,15 -j 2
run bench_3d "$rtg" bench --moves3d cases/moves3d.csv -j 2 --out "$out/bench3d.csv"
run track3d_moves "$b/tests/test_track3d" moves cases/plan_3d.ini cases/moves3d.csv cases/tuned_noreplan.fll - 25 0.24 \
    cases/plants/3d.list cases/plants/train.list cases/plants/robust.list
run fuzzy_ch7 "$rtg" fuzzy cases/ch7.ini --fis cases/tuned.fll --out "$out/fuzzy_ch7.csv"
grep -h "exit" "$out"/*.txt | sort | uniq -c >&2
