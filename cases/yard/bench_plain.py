#!/usr/bin/env python3
"""CPU of the yard's plain moves in `rtg batch` (issue 13): the rows of
gen_yard.py N SEED with an empty stacks column, one `rtg batch` a build (or
a build with --set KEY=VALUE), the builds run in turn ROUNDS times so that
a shared machine's load falls on them alike; the CPU of the batch (its
worker processes included) from getrusage.

    python3 cases/yard/bench_plain.py [N] [SEED] [-j J] [--rounds R] RTG[:KEY=VALUE,...] ...
        (N = 10000, SEED = 13, J = 2, R = 1)

e.g. `... /work/main/build/cli/rtg build/cli/rtg` (main's build and this
one). Prints per entry: the batch's CPU (median over the rounds, each
round), its Ipopt iterations (all, median a move), the moves' median solve
time, how many optimal, how many rows (all columns but solve_s) are the
same as the first entry's and how many T differ from it by more than 1e-5.
"""
import csv
import io
import os
import resource
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    args = sys.argv[1:]
    jobs, rounds = "2", 1
    rest = []
    i = 0
    while i < len(args):
        if args[i] == "-j":
            jobs = args[i + 1]
            i += 2
        elif args[i] == "--rounds":
            rounds = int(args[i + 1])
            i += 2
        else:
            rest.append(args[i])
            i += 1
    nums = [a for a in rest[:2] if a.isdigit()]
    entries = rest[len(nums):]
    if not entries:
        sys.exit(__doc__)
    n = nums[0] if nums else "10000"
    seed = nums[1] if len(nums) > 1 else "13"
    gen = subprocess.run([sys.executable, os.path.join(HERE, "gen_yard.py"), n, seed], check=True,
                         capture_output=True, text=True).stdout
    rows = list(csv.reader(io.StringIO(gen)))
    case = os.path.join(HERE, "yard.ini")
    cpu = {e: [] for e in entries}
    summ = {}
    with tempfile.TemporaryDirectory() as tmp:
        moves = os.path.join(tmp, "plain.csv")
        with open(moves, "w") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(rows[0])
            nplain = 0
            for r in rows[1:]:
                if not r[5]:
                    w.writerow(r)
                    nplain += 1
        for _ in range(rounds):
            for k, e in enumerate(entries):
                rtg, _, sets = e.partition(":")
                extra = [x for kv in sets.split(",") if kv for x in ("--set", kv)]
                out = os.path.join(tmp, "s%d.csv" % k)
                b0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                subprocess.run([rtg, "batch", moves, case] + extra + ["-j", jobs, "--out", out],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                b1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu[e].append(b1.ru_utime - b0.ru_utime + b1.ru_stime - b0.ru_stime)
                try:
                    summ[e] = list(csv.DictReader(open(out)))
                except OSError:
                    summ[e] = []
    print("%d plain moves of gen_yard.py %s %s, rtg batch -j %s, CPU (getrusage, the workers included):" %
          (nplain, n, seed, jobs))
    ref = None
    for e in entries:
        s = summ[e]
        if ref is None:
            ref = s
        same = sum(1 for a, b in zip(s, ref) if {k: v for k, v in a.items() if k != "solve_s"} ==
                   {k: v for k, v in b.items() if k != "solve_s"})
        moved = sum(1 for a, b in zip(s, ref) if a["T"] and b["T"] and
                    abs(float(a["T"]) - float(b["T"])) > 1e-5 * float(b["T"]))
        it = [int(r["iterations"]) for r in s]
        st = [float(r["solve_s"]) for r in s if r["solve_s"]]
        print("%s: CPU median %.1f s (rounds: %s), iterations %d (median %s a move), solve median %.4f s, "
              "optimal %d of %d; rows the same as the first entry's (all but solve_s): %d, T beyond 1e-5 of it: %d" %
              (e, statistics.median(cpu[e]), " ".join("%.1f" % c for c in cpu[e]), sum(it),
               statistics.median(it) if it else "-", statistics.median(st) if st else float("nan"),
               sum(r["status"] == "optimal" for r in s), len(s), same if len(s) == len(ref) else -1, moved))


if __name__ == "__main__":
    main()
