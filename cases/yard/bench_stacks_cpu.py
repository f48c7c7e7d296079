#!/usr/bin/env python3
"""CPU a move of the yard's moves over stacks (issue 13): each move a cold
`rtg plan` of cases/yard/yard.ini, the CPU of the child from getrusage, the
builds (or methods) interleaved move by move so that a shared machine's
load falls on both alike.

    python3 cases/yard/bench_stacks_cpu.py [N] [SEED] RTG[:KEY=VALUE,...] ...
        (N = 1000, SEED = 13: the moves of gen_yard.py N SEED that cross stacks)

e.g. `... build/cli/rtg:plan.stack_mu_max=0 build/cli/rtg` (the method before
and now, one build), or two builds. Prints per entry: the CPU a move (median,
quartiles, largest, all), how many <= 0.5 s, failures; then each entry's T
against the first's (the moves longer or shorter by more than 0.01 %).
"""
import csv
import io
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    args = sys.argv[1:]
    nums = [a for a in args[:2] if a.isdigit()]
    entries = args[len(nums):]
    if not entries:
        sys.exit(__doc__)
    n = nums[0] if nums else "1000"
    seed = nums[1] if len(nums) > 1 else "13"
    gen = subprocess.run([sys.executable, os.path.join(HERE, "gen_yard.py"), n, seed], check=True,
                         capture_output=True, text=True).stdout
    moves = [r for r in csv.DictReader(io.StringIO(gen)) if r["stacks"]]
    case = os.path.join(HERE, "yard.ini")
    res = {e: {} for e in entries}
    with tempfile.TemporaryDirectory() as tmp:
        for r in moves:
            mv = ["--set", "move.target=" + r["target"],
                  "--set", "move.d0=%.6g" % (float(r["start"]) - float(r["target"])),
                  "--set", "move.cable_start=" + r["cable_start"], "--set", "move.cable_end=" + r["cable_end"],
                  "--set", "plan.stacks=" + r["stacks"]]
            for e in entries:
                rtg, _, sets = e.partition(":")
                extra = [x for kv in sets.split(",") if kv for x in ("--set", kv)]
                js = os.path.join(tmp, "s.json")
                if os.path.exists(js):
                    os.remove(js)
                b0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                p = subprocess.run([rtg, "plan", case] + mv + extra + ["--json", js, "--out", os.path.join(tmp, "p.csv")],
                                   capture_output=True, text=True)
                b1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                try:
                    j = json.load(open(js))
                except (OSError, ValueError):
                    j = {}
                res[e][r["name"]] = (b1.ru_utime - b0.ru_utime + b1.ru_stime - b0.ru_stime, p.returncode, j.get("T"))
    print("%d moves over stacks of gen_yard.py %s %s, each a cold rtg plan, CPU (getrusage):" % (len(moves), n, seed))
    for e in entries:
        c = sorted(v[0] for v in res[e].values())
        q = statistics.quantiles(c, n=4)
        print("%s: median %.3f s, quartiles %.3f / %.3f s, largest %.2f s, all %.1f s, <= 0.5 s: %d of %d, failed %d" %
              (e, statistics.median(c), q[0], q[2], c[-1], sum(c), sum(x <= 0.5 for x in c), len(c),
               sum(v[1] != 0 for v in res[e].values())))
    base = entries[0]
    for e in entries[1:]:
        both = [k for k, v in res[base].items() if v[1] == 0 and v[2] and res[e][k][1] == 0 and res[e][k][2]]
        ratio = {k: res[e][k][2] / res[base][k][2] for k in both}
        if ratio:
            v = list(ratio.values())
            print("%s against %s, T over the %d moves both plan: median ratio %.5f, shorter by > 0.01 %%: %d, "
                  "longer by > 0.01 %%: %d, sum %.2f s against %.2f s" %
                  (e, base, len(v), statistics.median(v), sum(r < 0.9999 for r in v), sum(r > 1.0001 for r in v),
                   sum(res[e][k][2] for k in both), sum(res[base][k][2] for k in both)))
            for k in sorted(ratio, key=lambda k: -ratio[k]):
                if abs(ratio[k] - 1) > 1e-4:
                    print("  %s: T %.3f s -> %.3f s (%+.2f %%)" % (k, res[base][k][2], res[e][k][2], 100 * (ratio[k] - 1)))


if __name__ == "__main__":
    main()
