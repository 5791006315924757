#!/usr/bin/env python3
"""The incremental store, measured and checked (docs/graph.md, "The incremental store").

Runs `switchyard graph LIB --store S --json J` on a synthetic library and on edited copies of it:
a full build into an empty store, then one mode added, one mode changed, the modes reordered,
the modes renamed. For each run it prints wall and CPU seconds (of the child process), what the
store computed and read, and the store's size; and it checks that every JSON is byte-identical
to a build of the same library without the store, and that each edit computed exactly what it
must (2N + 1 pairs and 1 tube for an added mode, 2N - 1 pairs and 1 tube for a changed one,
nothing for a reorder or a rename).

With --no-json the runs write no JSON (the store's own cost without the 357 MB output); the
store's results are then compared through the summary lines instead of the JSON.

usage: store_bench.py SWITCHYARD WORK_DIR [--modes N] [--seed S] [--no-json]
Exit status 0 when every check passes.
"""
import argparse
import os
import re
import resource
import subprocess
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument("switchyard")
ap.add_argument("work")
ap.add_argument("--modes", type=int, default=500)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--no-json", action="store_true", help="write no JSON; compare the summaries")
args = ap.parse_args()
SY, WORK, N = args.switchyard, args.work, args.modes
os.makedirs(WORK, exist_ok=True)
failures = []


def run(cmd):
    """Runs a command; returns (wall s, cpu s, stdout)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr[-3000:]}")
    return wall, cpu, p.stdout


def split(text):
    """The library text as (head, [mode blocks]); each block starts with its '# ---- mode' line."""
    parts = re.split(r"(?m)^(?=# ---- mode )", text)
    return parts[0], parts[1:]


def changed(block, factor):
    """The block with the first non-zero entry of its dynamics matrix A scaled by a factor near 1:
    another mode, still Hurwitz (A is block diagonal with blocks -g or [[0, 1], [-w^2, -2w]])."""
    line = re.search(r"(?m)^A = .*$", block)
    for m in re.finditer(r"-?[0-9][0-9.e+-]*", line.group(0)):
        if float(m.group(0)) != 0.0:
            a, b = line.start() + m.start(), line.start() + m.end()
            return block[:a] + repr(float(m.group(0)) * factor) + block[b:]
    raise ValueError("a dynamics matrix without a non-zero entry")


def renamed(block, suffix):
    return re.sub(r'(?m)^name = "([A-Za-z0-9_]+)"', lambda m: f'name = "{m.group(1)}{suffix}"', block, count=1)


def write(name, head, blocks):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write(head + "".join(blocks))
    return path


base = os.path.join(WORK, f"synth{N}.toml")
run([SY, "synth", "--modes", str(N), "--seed", str(args.seed), "--no-density", "-o", base])
head, blocks = split(open(base).read())
assert len(blocks) == N, f"expected {N} mode blocks"
extra = renamed(changed(blocks[N // 2], 1.01), "_added")
libraries = [
    ("full build", base, N, N * N),
    ("add one mode", write("added.toml", head, blocks + [extra]), 1, 2 * N + 1),
    ("change one mode", write("changed.toml", head, blocks[:N // 3] + [changed(blocks[N // 3], 0.99)] + blocks[N // 3 + 1:]), 1,
     2 * N - 1),
    ("reorder", write("reordered.toml", head, blocks[::-1]), 0, 0),
    ("rename", write("renamed.toml", head, [renamed(b, "_x") for b in blocks]), 0, 0),
]

store = os.path.join(WORK, "store.sqlite")
for suffix in ("", "-wal", "-shm"):
    if os.path.exists(store + suffix):
        os.remove(store + suffix)

print(f"switchyard graph --store at N = {N} (seed {args.seed}), {os.cpu_count()} cores, {'no JSON' if args.no_json else 'with --json'}, "
      f"load average {os.getloadavg()[0]:.1f} at the start")
print("wall and cpu: the whole process (load, store, analysis, Algorithm 1, JSON); analysis: the tube and pair stages")
print("(with the store: looking up, reading and decoding included), wall seconds as the summary prints them")
print(f"{'run':<18}{'wall s':>9}{'cpu s':>9}{'analysis':>9}{'tubes':>7}{'pairs':>9}{'read':>9}{'store MB':>10}"
      "   without store: wall s, cpu s, analysis s")
full = None
for label, lib, want_tubes, want_pairs in libraries:
    ref_json = os.path.join(WORK, "reference.json")
    out_json = os.path.join(WORK, "stored.json")
    ref_wall, ref_cpu, ref_out = run([SY, "graph", lib] + ([] if args.no_json else ["--json", ref_json]))
    wall, cpu, out = run([SY, "graph", lib, "--store", store] + ([] if args.no_json else ["--json", out_json]))
    m = re.search(r"computed (\d+) tubes and (\d+) pairs, read (\d+) tubes and (\d+) pairs", out)
    tubes, pairs, read = int(m.group(1)), int(m.group(2)), int(m.group(4))
    stages = lambda text: sum(map(float, re.search(r"time: tubes ([0-9.]+) s, pairs ([0-9.]+) s", text).groups()))
    analysis, ref_analysis = stages(out), stages(ref_out)
    size = sum(os.path.getsize(store + s) for s in ("", "-wal") if os.path.exists(store + s)) / 1e6
    print(f"{label:<18}{wall:9.2f}{cpu:9.2f}{analysis:9.2f}{tubes:7d}{pairs:9d}{read:9d}{size:10.1f}"
          f"   {ref_wall:.2f}, {ref_cpu:.2f}, {ref_analysis:.2f}")
    if full is None:
        full = (wall, cpu, analysis)
    summary = lambda text: [l for l in text.splitlines() if l.startswith(("transitions:", "rejected:", "submodes:"))]
    if args.no_json and summary(out) != summary(ref_out):
        failures.append(f"{label}: the summary differs from the build without the store")
    if not args.no_json and open(ref_json, "rb").read() != open(out_json, "rb").read():
        failures.append(f"{label}: the JSON differs from the build without the store")
    if tubes != want_tubes or pairs != want_pairs:
        failures.append(f"{label}: computed {tubes} tubes and {pairs} pairs, expected {want_tubes} and {want_pairs}")
    if label != "full build":
        print(f"{'':<18}{100 * wall / full[0]:8.1f}%{100 * cpu / full[1]:8.1f}%{100 * analysis / full[2]:8.1f}%"
              "  of the full build through the store")

print(f"load average {os.getloadavg()[0]:.1f} at the end")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
