#!/usr/bin/env python3
"""Random combinations of the family's effects (issue 16), from a fixed seed.

The family (cases/plants/family.list) takes each effect alone at the ends of
its range and three hand-made combinations. A crane in service has several
small errors at once, none at its worst; this draws N such cranes. Each
effect of the issue's list is present with probability 1/2, at a level drawn
uniformly within the issue's range (the damping scale log-uniformly in
0.3..3, a sign drawn for the signed ones):
  trolley_gain, hoist_gain 0.9..1.1; trolley_lag, hoist_lag 0..0.3 s;
  damping_r_scale = damping_alpha_scale 0.3..3; r_x (initial swing) 0..0.2 m;
  noise_sd 0..10 mm; sense_delay 0..0.1 s at sense_rate 10 Hz; wind_force
  0..2 kN with gusts of 0..25 % of it; cable_offset 0..0.1 m.
At least two effects per crane (a draw with fewer is drawn again).

usage: python3 cases/plants/gen_mix.py [N] [SEED] [DIR] [SET]
  (defaults 24, 1, the folder of this script, mix): writes DIR/SET/SET_NN.ini
  and DIR/SET.list, and prints the list. A noisy crane's noise seed is
  1000 * SEED + its index (0-based). The sets in the repository:
    gen_mix.py 24 1 cases/plants mix        the yardstick (never trained on),
      flown by ./build/tuner/rtg_track_family cases/ch7.ini cases/tuned.fll
      cases/plants/mix.list 3,7,12,15 -j 2
    gen_mix.py 16 2 cases/plants train_mix  combinations to train on
      (cases/plants/train.list names the ones it trains on)
    gen_mix.py 16 3 cases/plants select_mix the multi-start's held-out
      selection plants (cases/tune_ch7.ini: [tune] select_plants)
  (test plants_mix_generated regenerates them and compares.)
"""
import math
import os
import random
import sys


def draw(rng):
    keys = []
    if rng.random() < 0.5:
        keys.append(("trolley_gain", round(rng.uniform(0.9, 1.1), 3)))
    if rng.random() < 0.5:
        keys.append(("hoist_gain", round(rng.uniform(0.9, 1.1), 3)))
    if rng.random() < 0.5:
        keys.append(("trolley_lag", round(rng.uniform(0.0, 0.3), 3)))
    if rng.random() < 0.5:
        keys.append(("hoist_lag", round(rng.uniform(0.0, 0.3), 3)))
    if rng.random() < 0.5:
        d = round(math.exp(rng.uniform(math.log(0.3), math.log(3.0))), 3)
        keys += [("damping_r_scale", d), ("damping_alpha_scale", d)]
    if rng.random() < 0.5:
        keys.append(("r_x", round(rng.choice((-1, 1)) * rng.uniform(0.0, 0.2), 3)))
    if rng.random() < 0.5:
        keys.append(("noise_sd", round(rng.uniform(0.0, 0.01), 4)))
    if rng.random() < 0.5:
        keys += [("sense_rate", 10), ("sense_delay", round(rng.uniform(0.0, 0.1), 3))]
    if rng.random() < 0.5:
        f = round(rng.choice((-1, 1)) * rng.uniform(0.0, 2000.0))
        keys += [("wind_force", f), ("wind_gust", round(abs(f) * rng.uniform(0.0, 0.25)))]
    if rng.random() < 0.5:
        keys.append(("cable_offset", round(rng.choice((-1, 1)) * rng.uniform(0.0, 0.1), 3)))
    return keys


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 24
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    out = sys.argv[3] if len(sys.argv) > 3 else os.path.dirname(os.path.abspath(__file__))
    sset = sys.argv[4] if len(sys.argv) > 4 else "mix"
    rng = random.Random(seed)
    os.makedirs(os.path.join(out, sset), exist_ok=True)
    # the yardstick's headers as they were; another set names itself
    tag = "%d %d" % (n, seed) if sset == "mix" else "%d %d DIR %s" % (n, seed, sset)
    names = []
    for i in range(n):
        keys = draw(rng)
        while len({k for k, _ in keys if k not in ("damping_alpha_scale", "sense_rate", "wind_gust")}) < 2:
            keys = draw(rng)
        name = "%s_%02d" % (sset, i + 1)
        with open(os.path.join(out, sset, name + ".ini"), "w") as f:
            f.write("; gen_mix.py %s: crane %d of the random combinations (issue 16)\n" % (tag, i + 1))
            f.write("[plant]\nname = %s\n" % name)
            if any(k == "noise_sd" for k, _ in keys):
                f.write("seed = %d\n" % (1000 * seed + i))
            for k, v in keys:
                f.write("%s = %s\n" % (k, v))
        names.append(sset + "/" + name + ".ini")
    with open(os.path.join(out, sset + ".list"), "w") as f:
        f.write("# gen_mix.py %s: random combinations of the family's effects (issue 16),\n" % tag)
        if sset == "mix":
            f.write("# none trained on; see cases/plants/gen_mix.py for the ranges.\n")
        else:
            f.write("# see cases/plants/gen_mix.py for the ranges and what the set is for.\n")
        for nm in names:
            f.write(nm + "\n")
    print("\n".join(names))


if __name__ == "__main__":
    main()
