#!/usr/bin/env python3
"""switchyard graph under mpirun (docs/graph.md, "Graph construction over MPI").

- 2 and 3 ranks (oversubscribed on loopback) write the JSON of the one-process run, byte for byte;
- a rank killed mid-run (SIGKILL to the process of rank 1) makes the job fail with a non-zero
  exit and a message, and leaves no output file.

usage: mpi_cli.py MPIEXEC SWITCHYARD WORK_DIR
"""
import os
import shutil
import subprocess
import sys

from mpi_util import ENV as env, kill_rank, killed_job_failures
from mpi_util import mpirun as mpirun_k

MPIEXEC, SY, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
failures = []


def path(name):
    return os.path.join(WORK, name)


def mpirun(k, args):
    return mpirun_k(MPIEXEC, k, [SY] + args)


lib = path("lib.toml")
subprocess.run([SY, "synth", "--modes", "30", "--seed", "2", "--no-density", "-o", lib], check=True, capture_output=True)
subprocess.run([SY, "graph", lib, "--json", path("one.json")], check=True, capture_output=True)
one = open(path("one.json"), "rb").read()
for k in (2, 3):
    p = subprocess.run(mpirun(k, ["graph", lib, "--json", path(f"k{k}.json")]), capture_output=True, text=True, env=env, timeout=600)
    if p.returncode != 0:
        failures.append(f"{k} ranks: exit {p.returncode}\n{p.stderr[-2000:]}")
    elif open(path(f"k{k}.json"), "rb").read() != one:
        failures.append(f"{k} ranks: the JSON differs from the one-process run")
    elif f"mpi: {k} ranks" not in p.stdout:
        failures.append(f"{k} ranks: no MPI summary line: {p.stdout[-500:]}")


# A run long enough to be killed in the middle (300 modes: several seconds on any machine).
big = path("big.toml")
subprocess.run([SY, "synth", "--modes", "300", "--seed", "3", "--no-density", "-o", big], check=True, capture_output=True)
out = path("killed.json")
job = subprocess.Popen(mpirun(2, ["graph", big, "--json", out]), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
problem = kill_rank(job, 1)
if problem:
    failures.append(problem)
_, err = job.communicate(timeout=300)
if problem is None:
    failures += killed_job_failures(job, err, out, WORK)

for f in failures:
    print("FAIL:", f)
print(f"mpi_cli: {len(failures)} failures")
sys.exit(1 if failures else 0)
