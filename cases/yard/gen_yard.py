#!/usr/bin/env python3
"""Yard benchmark moves for `rtg batch` (issue 13), from a fixed seed.

    python3 cases/yard/gen_yard.py [N] [SEED] > moves.csv    (N = 10000, SEED = 13)

The yard of cases/yard/yard.ini: seven container rows 2.85 m apart at
X = 0, 2.85, ..., 17.1 m (the trolley's whole range), tiers 2.59 m high.
Each move picks a container from one row and lands it on another:
  start        row centre of the pick-up row (global X, m)
  target       row centre of the landing row (another row)
  cable_start  the spreader hoisted to 4-7 m of cable (uniform, 1 cm)
  cable_end    landing on a stack of 0-4 tiers: 17.5 - 2.59 k m
  stacks       one move in ten crosses stacks: every row strictly between
               start and target holds 1-5 tiers (x = centre -+ 1.22 m, the
               container's half width; height 2.59 tiers m)
Moves whose start and target rows are adjacent have no row between them,
so no stacks. The spreader clears five tiers (12.95 m + the 0.3 m margin)
only near the hoist's top (l <= 4.25 m of the 4 m minimum).
"""
import random
import sys

ROW = 2.85
TIER = 2.59
Z_T = 17.5
NROWS = 7


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 13
    rnd = random.Random(seed)
    out = sys.stdout
    out.write("name,start,target,cable_start,cable_end,stacks\n")
    for i in range(n):
        s = rnd.randrange(NROWS)
        t = rnd.randrange(NROWS - 1)
        if t >= s:
            t += 1
        cs = round(rnd.uniform(4.0, 7.0), 2)
        k = rnd.randrange(5)
        ce = round(Z_T - TIER * k, 2)
        stacks = ""
        if rnd.random() < 0.1 and abs(s - t) > 1:
            lo, hi = min(s, t), max(s, t)
            parts = []
            for r in range(lo + 1, hi):
                tiers = rnd.randint(1, 5)
                x = r * ROW
                parts.append("%.2f %.2f %.2f" % (x - 1.22, x + 1.22, tiers * TIER))
            stacks = "; ".join(parts)
        out.write("y%05d,%.2f,%.2f,%.2f,%.2f,%s\n" % (i + 1, s * ROW, t * ROW, cs, ce, stacks))


if __name__ == "__main__":
    main()
