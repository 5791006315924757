#!/usr/bin/env python3
"""switchyard graph --store under mpirun (docs/graph.md, "The store under MPI").

- 2 and 3 ranks (oversubscribed on loopback), each on its own store: cold (everything computed),
  warm (nothing computed), then the library with one mode added (its 2N + 1 pairs and its tube
  computed): every JSON is byte for byte the one of the one-process run without the store, and
  every store line (what was computed and read) is the one of a one-process run on a store in
  the same state;
- a file that is not a store: exit 7 from the job with the message, no output;
- a rank killed mid-run (SIGKILL to rank 1): a non-zero exit, a message, no output file; the
  store then passes `store info --verify`, and a one-process run on it writes the JSON of a
  build without the store and computes only what the store lacks.

usage: mpi_store_cli.py MPIEXEC SWITCHYARD WORK_DIR
"""
import os
import re
import shutil
import subprocess
import sys

from mpi_util import ENV, kill_rank, killed_job_failures, mpirun

MPIEXEC, SY, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
failures = []
N = 30


def path(name):
    return os.path.join(WORK, name)


def run(command, what, ranks=1):
    cmd = [SY] + command if ranks == 1 else mpirun(MPIEXEC, ranks, [SY] + command)
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV, timeout=600)
    if p.returncode != 0:
        failures.append(f"{what}: exit {p.returncode}\n{p.stderr[-2000:]}")
    return p.stdout


def store_line(out, store):
    """The counts of the store line: (tubes computed, pairs computed, tubes read, pairs read)."""
    m = re.search(re.escape(f"store {store}: ") + r"computed (\d+) tubes and (\d+) pairs, read (\d+) tubes and (\d+) pairs", out)
    return tuple(int(x) for x in m.groups()) if m else None


def same_file(a, b, what):
    if not os.path.exists(a) or open(a, "rb").read() != open(b, "rb").read():
        failures.append(f"{what}: {a} differs from {b}")


def with_added_mode(lib, out):
    """The library with one more mode: a copy of its middle mode with A's first non-zero entry
    scaled by 1.01 (still Hurwitz: A is block diagonal with blocks -g or [[0, 1], [-w^2, -2w]])."""
    text = open(lib).read()
    blocks = re.split(r"(?m)^(?=# ---- mode )", text)
    block = blocks[1 + N // 2]
    line = re.search(r"(?m)^A = .*$", block)
    num = next(m for m in re.finditer(r"-?[0-9][0-9.e+-]*", line.group(0)) if float(m.group(0)) != 0.0)
    a, b = line.start() + num.start(), line.start() + num.end()
    block = block[:a] + repr(float(num.group(0)) * 1.01) + block[b:]
    block = re.sub(r'(?m)^name = "([A-Za-z0-9_]+)"', lambda m: f'name = "{m.group(1)}_added"', block, count=1)
    with open(out, "w") as f:
        f.write(text + block)
    return out


lib = path("lib.toml")
run(["synth", "--modes", str(N), "--seed", "2", "--no-density", "-o", lib], "synth")
added = with_added_mode(lib, path("added.toml"))
for name, library in (("lib", lib), ("added", added)):
    run(["graph", library, "--json", path(f"{name}-ref.json")], f"{name}: the build without the store")

# One process on a store, step by step: the counts each MPI run must report.
steps = [("cold", lib, (N, N * N, 0, 0)), ("warm", lib, (0, 0, 0, N * N)), ("added", added, (1, 2 * N + 1, N, N * N))]
one = path("one.sqlite")
expected = {}
for step, library, want in steps:
    got = store_line(run(["graph", library, "--store", one, "--json", path("one.json")], f"one process, {step}"), one)
    same_file(path("one.json"), path(f"{'added' if library == added else 'lib'}-ref.json"), f"one process, {step}")
    if got != want:
        failures.append(f"one process, {step}: the store line says {got}, expected {want}")
    expected[step] = got

for k in (2, 3):
    store = path(f"k{k}.sqlite")
    for step, library, _ in steps:
        out_json = path(f"k{k}-{step}.json")
        out = run(["graph", library, "--store", store, "--json", out_json], f"{k} ranks, {step}", ranks=k)
        same_file(out_json, path(f"{'added' if library == added else 'lib'}-ref.json"), f"{k} ranks, {step}")
        if store_line(out, store) != expected[step]:
            failures.append(f"{k} ranks, {step}: the store line says {store_line(out, store)}, the one-process run {expected[step]}")
        if f"mpi: {k} ranks" not in out:
            failures.append(f"{k} ranks, {step}: no MPI summary line: {out[-500:]}")
    run(["store", "info", store, "--verify"], f"{k} ranks: store info --verify")

# --- an unusable store: exit 7 from the job, a message, no output -------------------------------
bad, bad_out = path("bad.sqlite"), path("bad.json")
with open(bad, "w") as f:
    f.write("not a SQLite database\n")
p = subprocess.run(mpirun(MPIEXEC, 2, [SY, "graph", lib, "--store", bad, "--json", bad_out]), capture_output=True, text=True, env=ENV,
                   timeout=600)
if p.returncode != 7 or "not a SQLite database" not in p.stderr or os.path.exists(bad_out):
    failures.append(f"a foreign file as the store under MPI: exit {p.returncode}, output left: {os.path.exists(bad_out)}\n{p.stderr[-1000:]}")

# --- a rank killed mid-run ----------------------------------------------------------------------
big = path("big.toml")
BIG = 300  # 90 000 pairs: several seconds on any machine
run(["synth", "--modes", str(BIG), "--seed", "3", "--no-density", "-o", big], "synth big")
run(["graph", big, "--json", path("big-ref.json")], "big: the build without the store")
store, out = path("killed.sqlite"), path("killed.json")
job = subprocess.Popen(mpirun(MPIEXEC, 2, [SY, "graph", big, "--store", store, "--json", out]), stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, env=ENV)
problem = kill_rank(job, 1, after=2.0)
if problem:
    failures.append(problem)
_, err = job.communicate(timeout=300)
if problem is None:
    failures += killed_job_failures(job, err, out, WORK)
    run(["store", "info", store, "--verify"], "after a killed rank: store info --verify")
    counts = store_line(run(["graph", big, "--store", store, "--json", path("after.json")], "after a killed rank: one process"), store)
    same_file(path("after.json"), path("big-ref.json"), "after a killed rank: the one-process run on the store")
    if counts is None or counts[1] + counts[3] != BIG * BIG:
        failures.append(f"after a killed rank: the one-process run computed and read {counts}")
    else:
        print(f"after a killed rank: the store held {counts[3]} of {BIG * BIG} pairs (the rerun read {counts[2]} tubes)")

for f in failures:
    print("FAIL:", f)
print(f"mpi_store_cli: {len(failures)} failures")
sys.exit(1 if failures else 0)
