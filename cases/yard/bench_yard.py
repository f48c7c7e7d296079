#!/usr/bin/env python3
"""The yard benchmark side by side (issue 13): `rtg batch` of gen_yard.py N
SEED (all rows, or --stacks: only the moves over stacks), one batch an entry
(a build, or a build with --set KEY=VALUE), the entries run in turn ROUNDS
times so that a shared machine's load falls on them alike; wall time and
the CPU of the batch (its worker processes included) from getrusage.

    python3 cases/yard/bench_yard.py [N] [SEED] [-j J] [--rounds R] [--stacks] RTG[:KEY=VALUE,...] ...
        (N = 1000, SEED = 13, J = 2, R = 1)

e.g. `... build/cli/rtg:plan.stack_plain_first=0 build/cli/rtg` (the method
before and now, one build). Prints per entry: wall and CPU (median over the
rounds, each round), optimal of all, Ipopt iterations of the moves over
stacks and of the plain ones; then against the first entry: the plain rows
that are the same (all columns but solve_s), the stack moves whose T is
longer / shorter by more than 1e-5 and by more than 0.05 % (listed), the
sum of the stack moves' T.
"""
import csv
import io
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    args = sys.argv[1:]
    jobs, rounds, stacks_only = "2", 1, False
    rest = []
    i = 0
    while i < len(args):
        if args[i] == "-j":
            jobs = args[i + 1]
            i += 2
        elif args[i] == "--rounds":
            rounds = int(args[i + 1])
            i += 2
        elif args[i] == "--stacks":
            stacks_only = True
            i += 1
        else:
            rest.append(args[i])
            i += 1
    nums = [a for a in rest[:2] if a.isdigit()]
    entries = rest[len(nums):]
    if not entries:
        sys.exit(__doc__)
    n = nums[0] if nums else "1000"
    seed = nums[1] if len(nums) > 1 else "13"
    gen = subprocess.run([sys.executable, os.path.join(HERE, "gen_yard.py"), n, seed], check=True,
                         capture_output=True, text=True).stdout
    rows = list(csv.reader(io.StringIO(gen)))
    over = {r[0] for r in rows[1:] if r[5]}
    case = os.path.join(HERE, "yard.ini")
    cpu = {e: [] for e in entries}
    wall = {e: [] for e in entries}
    summ = {}
    with tempfile.TemporaryDirectory() as tmp:
        moves = os.path.join(tmp, "moves.csv")
        nm = 0
        with open(moves, "w") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(rows[0])
            for r in rows[1:]:
                if r[5] or not stacks_only:
                    w.writerow(r)
                    nm += 1
        for _ in range(rounds):
            for k, e in enumerate(entries):
                rtg, _, sets = e.partition(":")
                extra = [x for kv in sets.split(",") if kv for x in ("--set", kv)]
                out = os.path.join(tmp, "s%d.csv" % k)
                b0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                t0 = time.monotonic()
                subprocess.run([rtg, "batch", moves, case] + extra + ["-j", jobs, "--out", out],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                wall[e].append(time.monotonic() - t0)
                b1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu[e].append(b1.ru_utime - b0.ru_utime + b1.ru_stime - b0.ru_stime)
                try:
                    summ[e] = {r["name"]: r for r in csv.DictReader(open(out))}
                except OSError:
                    summ[e] = {}
    print("%d moves (%d over stacks) of gen_yard.py %s %s, rtg batch -j %s, %d round(s); CPU from getrusage, "
          "the workers included:" % (nm, sum(1 for r in rows[1:] if r[5]), n, seed, jobs, rounds))
    for e in entries:
        s = summ[e]
        its = [int(r["iterations"]) for k, r in s.items() if k in over]
        itp = [int(r["iterations"]) for k, r in s.items() if k not in over]
        print("%s: wall median %.1f s (%s), CPU median %.1f s (%s), optimal %d of %d, iterations over stacks %d "
              "(median %s), plain %d" %
              (e, statistics.median(wall[e]), " ".join("%.1f" % c for c in wall[e]), statistics.median(cpu[e]),
               " ".join("%.1f" % c for c in cpu[e]), sum(r["status"] == "optimal" for r in s.values()), len(s),
               sum(its), statistics.median(its) if its else "-", sum(itp)))
    ref = summ[entries[0]]
    for e in entries[1:]:
        s = summ[e]
        plain = [k for k in ref if k not in over]
        same = sum(1 for k in plain if k in s and {a: v for a, v in s[k].items() if a != "solve_s"} ==
                   {a: v for a, v in ref[k].items() if a != "solve_s"})
        both = [k for k in ref if k in over and k in s and ref[k]["T"] and s[k]["T"] and
                ref[k]["status"] == "optimal" and s[k]["status"] == "optimal"]
        ratio = {k: float(s[k]["T"]) / float(ref[k]["T"]) for k in both}
        print("%s against %s: plain rows the same %d of %d; over stacks (%d both optimal): T longer by > 1e-5 %d, "
              "shorter %d; by > 0.05 %%: longer %d, shorter %d; sum of T %.2f s against %.2f s" %
              (e, entries[0], same, len(plain), len(both), sum(r > 1 + 1e-5 for r in ratio.values()),
               sum(r < 1 - 1e-5 for r in ratio.values()), sum(r > 1.0005 for r in ratio.values()),
               sum(r < 0.9995 for r in ratio.values()), sum(float(s[k]["T"]) for k in both),
               sum(float(ref[k]["T"]) for k in both)))
        for k in sorted(ratio, key=lambda k: -ratio[k]):
            if abs(ratio[k] - 1) > 5e-4:
                print("  %s: T %.4f s -> %.4f s (%+.3f %%)" % (k, float(ref[k]["T"]), float(s[k]["T"]),
                                                               100 * (ratio[k] - 1)))


if __name__ == "__main__":
    main()
