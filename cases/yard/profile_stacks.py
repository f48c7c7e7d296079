#!/usr/bin/env python3
"""Where a yard move over stacks spends its time (issue 13): each named move
of gen_yard.py N SEED a cold `rtg plan` of cases/yard/yard.ini under
callgrind, its instructions split into Ipopt's linear solver (MUMPS: the
factorisations, how many and what each costs, and the solves), the NLP's
rows and Jacobians (plan.c compute_rows: the RK4 sweeps with sensitivities)
and the dense re-flight (extract_and_verify), per iteration.

    python3 cases/yard/profile_stacks.py RTG [N] [SEED] [--ldl] NAME ...
        (N = 1000, SEED = 13; e.g. y00044 y00736 y00454; --ldl: with
        [plan] stack_linear_solver = ldl, planner/ma27_ldl.c in MUMPS's place)

Instruction counts, not times: they do not depend on the machine's load
(callgrind is ~50x slower than a plain run: a move of 0.3 s takes ~15 s).
"""
import csv
import io
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def calls(path, names):
    """calls of the functions whose names contain one of names (callgrind's cfn/calls lines)"""
    fn, count, cur = {}, {}, None
    for line in open(path):
        m = re.match(r"(c?fn)=\((\d+)\)(?: (.*))?", line)
        if m:
            kind, i, n = m.groups()
            if n:
                fn[i] = n.strip()
            if kind == "cfn":
                cur = i
            continue
        m = re.match(r"calls=(\d+)", line)
        if m and cur:
            count[cur] = count.get(cur, 0) + int(m.group(1))
    return {k: sum(c for i, c in count.items() if k in fn.get(i, "")) for k in names}


def inclusive(path, pats):
    out = subprocess.run(["callgrind_annotate", "--inclusive=yes", path], capture_output=True, text=True).stdout
    res = {}
    for p in pats:
        res[p] = 0
        for line in out.splitlines():
            if p in line:
                res[p] = int(line.split()[0].replace(",", ""))
                break
    return res


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    rtg = args.pop(0)
    nums = []
    while args and args[0].isdigit():
        nums.append(args.pop(0))
    n = nums[0] if nums else "1000"
    seed = nums[1] if len(nums) > 1 else "13"
    ldl = "--ldl" in args
    if ldl:
        args.remove("--ldl")
    if not args:
        sys.exit(__doc__)
    gen = subprocess.run([sys.executable, os.path.join(HERE, "gen_yard.py"), n, seed], check=True,
                         capture_output=True, text=True).stdout
    rows = {r["name"]: r for r in csv.DictReader(io.StringIO(gen))}
    case = os.path.join(HERE, "yard.ini")
    print("move: stacks, iterations (Jacobians), instructions all / an iteration; %s (factorisations: " %
          ("LDL (ma27_ldl.c)" if ldl else "MUMPS") + "share, count, each; solves); NLP rows; re-flight")
    with tempfile.TemporaryDirectory() as tmp:
        for name in args:
            r = rows.get(name)
            if r is None or not r["stacks"]:
                print("%s: not a move over stacks of gen_yard.py %s %s" % (name, n, seed))
                continue
            mv = ["--set", "move.target=" + r["target"],
                  "--set", "move.d0=%.6g" % (float(r["start"]) - float(r["target"])),
                  "--set", "move.cable_start=" + r["cable_start"], "--set", "move.cable_end=" + r["cable_end"],
                  "--set", "plan.stacks=" + r["stacks"]]
            if ldl:
                mv += ["--set", "plan.stack_linear_solver=ldl"]
            out = os.path.join(tmp, "cg.out")
            p = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, rtg, "plan", case] + mv +
                               ["--out", "/dev/null"], capture_output=True, text=True)
            m = re.search(r"(\d+) iterations", p.stderr)
            it = int(m.group(1)) if m else 0
            inc = inclusive(out, ["PROGRAM TOTALS", "???:dmumps_c ", "MumpsSolverInterface::Factorization(bool",
                                  "MumpsSolverInterface::Solve(int", "plan.c:compute_rows", "plan.c:extract_and_verify",
                                  "Ma27TSolverInterface::Factorization(int", "Ma27TSolverInterface::Backsolve(int"])
            c = calls(out, ["MumpsSolverInterface::Factorization", "cb_jac", "Ma27TSolverInterface::Factorization"])
            if ldl:
                # the same columns: "MUMPS" is then the linear solver behind Ipopt's MA27 interface
                inc["???:dmumps_c "] = inc["Ma27TSolverInterface::Factorization(int"] + \
                    inc["Ma27TSolverInterface::Backsolve(int"]
                inc["MumpsSolverInterface::Factorization(bool"] = inc["Ma27TSolverInterface::Factorization(int"]
                inc["MumpsSolverInterface::Solve(int"] = inc["Ma27TSolverInterface::Backsolve(int"]
                c["MumpsSolverInterface::Factorization"] = c["Ma27TSolverInterface::Factorization"]
            tot = inc["PROGRAM TOTALS"] or 1
            nf = c["MumpsSolverInterface::Factorization"] or 1
            print("%s: %d stacks, %d iterations (%d Jacobians), %.2fe9 / %.1fe6; solver %.0f %% (factorisations %.0f %%, "
                  "%d, %.1fe6 each; solves %.0f %%); NLP rows %.0f %%; re-flight %.0f %%" %
                  (name, len(r["stacks"].split(";")), it, c["cb_jac"], tot / 1e9, tot / max(it, 1) / 1e6,
                   100 * inc["???:dmumps_c "] / tot, 100 * inc["MumpsSolverInterface::Factorization(bool"] / tot, nf,
                   inc["MumpsSolverInterface::Factorization(bool"] / nf / 1e6,
                   100 * inc["MumpsSolverInterface::Solve(int"] / tot, 100 * inc["plan.c:compute_rows"] / tot,
                   100 * inc["plan.c:extract_and_verify"] / tot), flush=True)


if __name__ == "__main__":
    main()
