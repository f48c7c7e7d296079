#!/usr/bin/env python3
"""Benchmark of the moves over stacks (issues 13, 17): the yard's stack moves
planned by each method side by side, in one run:
    plain     [plan] stack_strategy = plain (the plain move's guess; two
              methods before)
    uncapped  skyline guess, Ipopt's own adaptive barrier parameter
              ([plan] stack_mu_max = 0: the method before)
    now       yard.ini as it is (skyline guess, stack_mu_max = 1e-2,
              stack_linear_solver = ldl: planner/ma27_ldl.c in MUMPS's
              place, stack_warm = 0: every move from its own cold start)
    ldl       [plan] stack_linear_solver = ldl (today the same as now)
    ldlwarm   ldl with stack_warm = 1 (each move warm-started from the
              nearest solved one of its chain over the same stacks)
    mumps     stack_linear_solver = mumps, stack_warm = 1 (yard.ini before
              stack_warm: MUMPS, warm chains)
    second    now with [plan] stack_second_mu_max = 5e-3 (a second cold
              start with that barrier cap, the lower T kept)

    python3 cases/yard/bench_stacks.py RTG [N] [SEED] [-j J] [--methods a,b,..]
        (N = 1000, SEED = 13: the moves of gen_yard.py N SEED that cross
        stacks; --methods: default uncapped,now; plain takes ~4 s a move)

Each method is one `rtg batch` of those moves on the yard case (with
stack_warm = 1 the chains over the same stacks are those of the whole
yard's batch: no chain over stacks reaches chain_max).
Prints per method: optimal / failed, the batch's CPU time (user + system of
the batch and its workers: the machine may be shared, so CPU, not wall), the
plan time (solve_s, wall) median, quartiles, largest and how many <= 0.5 s,
the iterations (median, largest, total), and against the first method, over
the moves both plan optimally, the T ratio (median, range) and how many are
longer or shorter by more than 0.01 %.
"""
import csv
import os
import resource
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
METHODS = {
    "plain": ["--set", "plan.stack_strategy=plain", "--set", "plan.stack_mu_max=0"],
    "uncapped": ["--set", "plan.stack_mu_max=0"],
    "now": [],
    "sr1": ["--set", "plan.stack_hessian=sr1"],
    "exact": ["--set", "plan.stack_hessian=exact"],
    "ldl": ["--set", "plan.stack_linear_solver=ldl"],
    "ldlwarm": ["--set", "plan.stack_linear_solver=ldl", "--set", "plan.stack_warm=1"],
    "mumps": ["--set", "plan.stack_linear_solver=mumps", "--set", "plan.stack_warm=1"],
    "second": ["--set", "plan.stack_second_mu_max=5e-3"],
}


def run_batch(rtg, moves, method, jobs, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    cmd = [rtg, "batch", moves, os.path.join(HERE, "yard.ini")] + METHODS[method] + ["-j", str(jobs), "--out", out]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(out) as f:
        rows = {r["name"]: r for r in csv.DictReader(f)}
    return cpu, rows


def main():
    args = [a for a in sys.argv[1:]]
    jobs = 2
    methods = ["uncapped", "now"]
    if "-j" in args:
        i = args.index("-j")
        jobs = int(args[i + 1])
        del args[i:i + 2]
    if "--methods" in args:
        i = args.index("--methods")
        methods = args[i + 1].split(",")
        del args[i:i + 2]
        if any(m not in METHODS for m in methods):
            sys.exit("methods: %s" % ", ".join(METHODS))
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
        print("%d of the %s moves of gen_yard.py %s %s cross stacks; rtg batch -j %d per method" %
              (len(lines) - 1, n, n, seed, jobs), flush=True)
        res = {}
        for m in methods:
            res[m] = run_batch(rtg, moves, m, jobs, os.path.join(tmp, m + ".csv"))
    print("%-34s" % "" + "".join("%14s" % m for m in methods))

    def row(label, fn, fmt):
        print("%-34s" % label + "".join("%14s" % (fmt % fn(m)) for m in methods))

    def ok(m):
        return [r for r in res[m][1].values() if r["status"] == "optimal"]

    def col(m, key):
        return [float(r[key] or 0) for r in res[m][1].values()]

    def q(m, key, i):
        return statistics.quantiles(col(m, key), n=4)[i]

    row("moves", lambda m: len(res[m][1]), "%d")
    row("optimal", lambda m: len(ok(m)), "%d")
    row("failed", lambda m: len(res[m][1]) - len(ok(m)), "%d")
    row("batch CPU time, s", lambda m: res[m][0], "%.1f")
    row("plan time (solve_s) median, s", lambda m: statistics.median(col(m, "solve_s")), "%.2f")
    row("plan time quartile 1, s", lambda m: q(m, "solve_s", 0), "%.2f")
    row("plan time quartile 3, s", lambda m: q(m, "solve_s", 2), "%.2f")
    row("plan time largest, s", lambda m: max(col(m, "solve_s")), "%.2f")
    row("plan time <= 0.5 s", lambda m: sum(t <= 0.5 for t in col(m, "solve_s")), "%d")
    row("iterations median", lambda m: statistics.median(col(m, "iterations")), "%.0f")
    row("iterations largest", lambda m: max(col(m, "iterations")), "%.0f")
    row("iterations total", lambda m: sum(col(m, "iterations")), "%.0f")
    base = methods[0]
    for m in methods[1:]:
        both = [k for k, r in res[base][1].items()
                if r["status"] == "optimal" and res[m][1].get(k, {}).get("status") == "optimal"]
        ratio = {k: float(res[m][1][k]["T"]) / float(res[base][1][k]["T"]) for k in both}
        if ratio:
            v = list(ratio.values())
            print("%s against %s over the %d moves both plan: T ratio median %.5f, smallest %.4f, largest %.4f;"
                  " shorter by > 0.01 %%: %d, longer by > 0.01 %%: %d" %
                  (m, base, len(v), statistics.median(v), min(v), max(v), sum(r < 0.9999 for r in v),
                   sum(r > 1.0001 for r in v)))
            for k in sorted(ratio, key=lambda k: -ratio[k]):
                if abs(ratio[k] - 1) > 1e-4:
                    print("  %s: T %s %.3f s, %s %.3f s (%+.2f %%)" % (k, base, float(res[base][1][k]["T"]), m,
                                                                    float(res[m][1][k]["T"]), 100 * (ratio[k] - 1)))
    for m in methods:
        for k, r in sorted(res[m][1].items()):
            if r["status"] != "optimal":
                print("%s failed: %s %s after %s iterations: %s" % (m, k, r["status"], r["iterations"],
                                                                  r["message"][:160]))


if __name__ == "__main__":
    main()
