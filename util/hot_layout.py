#!/usr/bin/env python3
"""util/hot_layout.py: an order of util/hot_text.ld's functions, with empty lines between, that
spreads the lines a flight's period runs over the L1 instruction cache's sets (issue 13).

    valgrind --tool=callgrind --dump-instr=yes --toggle-collect=fz_flight \
        --callgrind-out-file=cg.out ./build/cli/rtg fuzzy cases/ch7.ini --fis cases/tuned.fll
    util/hot_layout.py cg.out ./build/cli/rtg [SEED] > section.txt

Each 64-byte line's share of the periods that run it (its most-run instruction's count over the
periods, at most 1) is added to its set (address bits 6-11: 64 sets of 8 ways, a 32 KB L1I); the
lines outside the section (libc, the PLT) stay where they are. An annealing over the functions'
order (the engine's, the model's and the flight loop's first, the tuner's after, track_step's clone
last) and the empty lines before each (0-8) minimises the sum over the sets of max(0, load - 7)^2.
Prints the loads before and after (stderr) and the SECTIONS body for util/hot_text.ld (stdout).
Placement only: the code and its bits are the same in any order."""
import collections
import math
import random
import re
import subprocess
import sys

NSET, LINE, WAYS = 64, 64, 8


def callgrind_counts(path):
    """instruction address -> executions, and address -> function name"""
    cnt, owner, names = collections.Counter(), {}, {}
    pos, skip, npos, cur = 0, False, 2, "?"
    for ln in open(path):
        ln = ln.rstrip("\n")
        if ln.startswith("positions:"):
            npos = len(ln.split()[1:])
            continue
        m = re.match(r"c?fn=\((\d+)\)(?: (.*))?", ln)
        if m:
            if m.group(2):
                names[m.group(1)] = m.group(2)
            if ln.startswith("fn="):
                cur = names[m.group(1)]
            continue
        if not ln or not (ln[0].isdigit() or ln[0] in "+-*"):
            if ln.startswith("calls="):
                skip = True
            continue
        parts = ln.split()
        p = parts[0]
        a = int(p, 16) if p.startswith("0x") else pos + int(p[1:]) if p[0] == "+" else \
            pos - int(p[1:]) if p[0] == "-" else pos if p == "*" else int(p)
        pos = a
        if skip:  # the line after calls= is the call's inclusive cost
            skip = False
            continue
        if len(parts) > npos:
            cnt[a] += int(parts[npos])
            owner[a] = cur
    return cnt, owner


def main():
    cg, binp = sys.argv[1], sys.argv[2]
    random.seed(int(sys.argv[3]) if len(sys.argv) > 3 else 2)
    cnt, owner = callgrind_counts(cg)
    syms = {}
    for ln in subprocess.run(["nm", "-S", binp], capture_output=True, text=True).stdout.splitlines():
        p = ln.split()
        if len(p) == 4 and p[2] in "tT":
            syms[p[3]] = (int(p[0], 16), int(p[1], 16))
    sec = [l.split() for l in subprocess.run(["readelf", "-SW", binp], capture_output=True,
                                              text=True).stdout.splitlines() if ".text.rtg_hot" in l][0]
    i = sec.index(".text.rtg_hot")
    s0, sz = int(sec[i + 2], 16), int(sec[i + 4], 16)
    funcs = sorted((a, z, n) for n, (a, z) in syms.items() if s0 <= a < s0 + sz and z > 0)
    # the load offset (valgrind maps a PIE elsewhere): the entry of the section's first function run
    f0 = next(n for a, z, n in funcs if n in set(owner.values()))
    off = min(a for a, f in owner.items() if f == f0) - syms[f0][0]
    # the periods: the count most of fz_flight's often-run instructions have (its loop's body)
    periods = collections.Counter(c for a, c in cnt.items() if owner[a] == "fz_flight" and c > 100).most_common(1)[0][0]
    lines = collections.defaultdict(int)
    for a, c in cnt.items():
        lines[a // LINE] = max(lines[a // LINE], c)
    prof, fixed = collections.defaultdict(dict), collections.defaultdict(float)
    for l, c in lines.items():
        va, share = l * LINE - off, min(c / periods, 1.0)
        hit = [(a, n) for a, z, n in funcs if a <= va < a + z]
        if hit:
            prof[hit[0][1]][(va - hit[0][0]) // LINE] = share
        else:
            fixed[l % NSET] += share
    # two groups kept as they are in the script: the engine's, the model's and the flight loop's
    # functions first, the tuner's (tuner/, track.c) after, track_step's clone last, so that edits
    # to track.c move only track.c's code; the order within each group and the gaps are free
    tuner = lambda n: n.startswith(("track_", "tune_", "ref_", "replan_"))
    order0 = [n for a, z, n in funcs if not tuner(n)] + \
        sorted((n for a, z, n in funcs if tuner(n)), key=lambda n: n == "track_step.avx2")
    ng = sum(not tuner(n) for n in order0)
    size = {n: z for a, z, n in funcs}

    def loads(order, gaps):
        L = collections.defaultdict(float, fixed)
        p = s0
        for n, g in zip(order, gaps):
            p = (p + LINE - 1) // LINE * LINE + LINE * g
            for r, s in prof[n].items():
                L[(p // LINE + r) % NSET] += s
            p += size[n]
        return L

    def cost(L):
        return sum(max(0.0, x - (WAYS - 1)) ** 2 for x in L.values())

    def show(tag, L):
        v = sorted(L[k] for k in range(NSET))
        print(f"{tag}: lines a period {sum(v):.0f} (section {sum(sum(p.values()) for p in prof.values()):.0f}), "
              f"set load max {v[-1]:.1f}, sets above {WAYS}: {sum(x > WAYS for x in v)}, "
              f"excess {sum(max(0, x - WAYS) for x in v):.1f}", file=sys.stderr)

    # the current layout's loads (its real addresses)
    L = collections.defaultdict(float, fixed)
    for a, z, n in funcs:
        for r, s in prof[n].items():
            L[(a // LINE + r) % NSET] += s
    show("now", L)
    best, n = None, len(order0)
    for rep in range(6):
        o, g = order0[:], [0] * n
        if rep:
            a, b = o[:ng], o[ng:-1]
            random.shuffle(a)
            random.shuffle(b)
            o = a + b + o[-1:]
        c, T = cost(loads(o, g)), 20.0
        for _ in range(20000):
            o2, g2 = o[:], g[:]
            if random.random() < 0.5:
                i = random.randrange(n - 1)
                j = random.randrange(ng) if i < ng else random.randrange(ng, n - 1)
                o2[i], o2[j] = o2[j], o2[i]
            else:
                i = random.randrange(n)
                g2[i] = max(0, min(8, g2[i] + random.choice((-1, 1))))
            c2 = cost(loads(o2, g2))
            if c2 < c or random.random() < math.exp((c - c2) / T):
                o, g, c = o2, g2, c2
            T *= 0.9996
        if best is None or c < best[0]:
            best = (c, o, g)
    c, o, g = best
    show("ordered", loads(o, g))
    for name, gap in zip(o, g):
        print("    . = ALIGN(64);")
        if gap:
            print(f"    . = . + (DEFINED(fz_flight) ? {LINE * gap} : 0);")
        print(f"    *(.text.{name})" if name.endswith(".avx2") else f"    *(.text.{name} .text.{name}.*)")


if __name__ == "__main__":
    main()
