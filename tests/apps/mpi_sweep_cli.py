#!/usr/bin/env python3
"""switchyard sweep under mpirun (docs/graph.md, "Sweep over MPI").

2 and 3 ranks (oversubscribed on loopback) write the CSV of the one-process sweep byte for byte,
and print its summary lines, for pairs of the example library (1-D references, a 300 x 300 grid)
and of a synthetic one (3-D references, 6 coordinates on a 6-point grid: 46 656 points).

usage: mpi_sweep_cli.py MPIEXEC SWITCHYARD EXAMPLE_LIBRARY WORK_DIR
"""
import os
import shutil
import subprocess
import sys

from mpi_util import ENV, mpirun

MPIEXEC, SY, EXAMPLE, WORK = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
failures = []


def path(name):
    return os.path.join(WORK, name)


def run(cmd, what):
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV, timeout=600)
    if p.returncode != 0:
        failures.append(f"{what}: exit {p.returncode}\n{p.stderr[-2000:]}")
    return p.stdout


def summary(out):
    return [line for line in out.splitlines() if line.startswith(("sweep ", "analyse_pair:"))]


synth = path("synth.toml")
run([SY, "synth", "--modes", "6", "--seed", "2", "--no-density", "-o", synth], "synth")
cases = [("example", [EXAMPLE, "--from", "cruise", "--to", "fast", "--grid", "300"]),
         ("example-back", [EXAMPLE, "--from", "fast", "--to", "cruise", "--grid", "300"]),
         ("synth", [synth, "--from", "m0000_TRK1_ALT3_SPD3", "--to", "m0003_TRK0_ALT3_SPD3", "--grid", "6"])]
for name, args in cases:
    ref = path(f"{name}-one.csv")
    one = summary(run([SY, "sweep"] + args + ["--csv", ref], f"{name}: one process"))
    if not one:
        failures.append(f"{name}: the one-process sweep printed no summary")
    for k in (2, 3):
        csv = path(f"{name}-k{k}.csv")
        out = run(mpirun(MPIEXEC, k, [SY, "sweep"] + args + ["--csv", csv]), f"{name}, {k} ranks")
        if not os.path.exists(csv) or open(csv, "rb").read() != open(ref, "rb").read():
            failures.append(f"{name}, {k} ranks: the CSV differs from the one-process sweep")
        if summary(out) != one:
            failures.append(f"{name}, {k} ranks: the summary differs: {summary(out)} against {one}")
        if f"mpi: {k} ranks" not in out:
            failures.append(f"{name}, {k} ranks: no MPI summary line: {out[-500:]}")

for f in failures:
    print("FAIL:", f)
print(f"mpi_sweep_cli: {len(failures)} failures")
sys.exit(1 if failures else 0)
