#!/usr/bin/env python3
"""Benchmark of the moves over stacks (issues 13, 17): the yard's stack moves
planned with [plan] stack_strategy = plain (the method before: the plain
move's guess) and skyline (the default: a rigid hoist-up, cross, lower
profile that clears the stacks as the cold guess), side by side, in one run.

    python3 cases/yard/bench_stacks.py RTG [N] [SEED] [-j J]
        (N = 1000, SEED = 13: the moves of gen_yard.py N SEED that cross stacks)

Each strategy is one `rtg batch` of those moves on the yard case (moves over
stacks are never warm-started from one another: every one is a cold plan).
Prints per strategy: optimal / failed, the batch's CPU time (user + system of
the batch and its workers: the machine may be shared, so CPU, not wall), the
median and largest plan time (solve_s) and iterations, and over the moves
both plan optimally, how many the skyline strategy plans faster than the
plain one and how many slower by more than 0.1 %, and the median T ratio.
"""
import csv
import os
import resource
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def run_batch(rtg, moves, strategy, jobs, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    cmd = [rtg, "batch", moves, os.path.join(HERE, "yard.ini"), "--set", "plan.stack_strategy=" + strategy,
           "-j", str(jobs), "--out", out]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(out) as f:
        rows = {r["name"]: r for r in csv.DictReader(f)}
    return cpu, rows


def main():
    args = [a for a in sys.argv[1:]]
    jobs = 2
    if "-j" in args:
        i = args.index("-j")
        jobs = int(args[i + 1])
        del args[i:i + 2]
    if not args:
        sys.exit(__doc__)
    rtg = args[0]
    n = args[1] if len(args) > 1 else "1000"
    seed = args[2] if len(args) > 2 else "13"
    gen = subprocess.run([sys.executable, os.path.join(HERE, "gen_yard.py"), n, seed], check=True,
                         capture_output=True, text=True).stdout.splitlines()
    lines = [gen[0]] + [l for l in gen[1:] if l.split(",")[5]]
    with tempfile.TemporaryDirectory() as tmp:
        moves = os.path.join(tmp, "stack_moves.csv")
        with open(moves, "w") as f:
            f.write("\n".join(lines) + "\n")
        print("%d of the %s moves of gen_yard.py %s %s cross stacks; rtg batch -j %d per strategy" %
              (len(lines) - 1, n, n, seed, jobs), flush=True)
        res = {}
        for st in ("plain", "skyline"):
            res[st] = run_batch(rtg, moves, st, jobs, os.path.join(tmp, st + ".csv"))
    print("%-34s %14s %14s" % ("", "plain (before)", "skyline (now)"))

    def row(label, fn, fmt):
        print("%-34s %14s %14s" % (label, fmt % fn("plain"), fmt % fn("skyline")))

    def ok(st):
        return [r for r in res[st][1].values() if r["status"] == "optimal"]

    def col(st, key):
        return [float(r[key] or 0) for r in res[st][1].values()]

    row("moves", lambda st: len(res[st][1]), "%d")
    row("optimal", lambda st: len(ok(st)), "%d")
    row("failed", lambda st: len(res[st][1]) - len(ok(st)), "%d")
    row("batch CPU time, s", lambda st: res[st][0], "%.1f")
    row("plan time (solve_s) median, s", lambda st: statistics.median(col(st, "solve_s")), "%.2f")
    row("plan time (solve_s) largest, s", lambda st: max(col(st, "solve_s")), "%.2f")
    row("iterations median", lambda st: statistics.median(col(st, "iterations")), "%.0f")
    row("iterations largest", lambda st: max(col(st, "iterations")), "%.0f")
    both = [k for k, r in res["plain"][1].items()
            if r["status"] == "optimal" and res["skyline"][1].get(k, {}).get("status") == "optimal"]
    ratio = [float(res["skyline"][1][k]["T"]) / float(res["plain"][1][k]["T"]) for k in both]
    if ratio:
        print("over the %d moves both plan: T(skyline) / T(plain) median %.5f, smallest %.4f, largest %.4f;"
              " skyline shorter by > 0.1 %%: %d, longer by > 0.1 %%: %d" %
              (len(ratio), statistics.median(ratio), min(ratio), max(ratio), sum(r < 0.999 for r in ratio),
               sum(r > 1.001 for r in ratio)))
    for st in ("plain", "skyline"):
        for k, r in sorted(res[st][1].items()):
            if r["status"] != "optimal":
                print("%s failed: %s %s after %s iterations: %s" % (st, k, r["status"], r["iterations"],
                                                                  r["message"][:160]))


if __name__ == "__main__":
    main()
