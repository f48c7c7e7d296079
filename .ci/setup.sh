#!/usr/bin/env bash
# Installs every Debian package rtg needs to build, test and plot (run as
# root; valgrind is for tests/valgrind.sh; OpenMPI for the optional
# cmake -DRTG_MPI=ON build of rtg batch; python3 for the test scripts and
# the case generators, cases/**/*.py; SuiteSparse and LAPACK for
# [plan] stack_linear_solver = ldl, planner/ma27_ldl.c). Idempotent: packages already
# present are not fetched again.
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libsundials-dev coinor-libipopt-dev libnlopt-dev libgsl-dev
      fuzzylite gnuplot-nox clang libclang-rt-14-dev valgrind
      libopenmpi-dev openmpi-bin python3 libsuitesparse-dev liblapack-dev)
missing=()
for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq "${missing[@]}"
fi
