#!/usr/bin/env python3
"""The result store from the command line, as it fails in practice (docs/graph.md).

- kill -9 of a build at several moments, then a rerun: the JSON is the one of a build without
  the store, and the store passes `store info --verify`;
- a file that is not SQLite, another application's SQLite database, a store whose rows were
  altered (a flipped byte in a pair row, a pair row moved to another key): exit code 7 with a
  message, no output written; --rebuild-store then gives the right JSON;
- two builds at once on one store, and `store info` while a build writes: all succeed, same JSON;
- gc after a library lost a mode deletes that mode's rows and a rerun computes nothing.

usage: store_cli.py SWITCHYARD WORK_DIR
"""
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import time

SY, WORK = sys.argv[1], sys.argv[2]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
failures = []
N = 30  # 900 pairs: a build takes a few seconds, long enough to be killed in the middle


def path(name):
    return os.path.join(WORK, name)


def run(args, expect=0):
    p = subprocess.run([SY] + args, capture_output=True, text=True, timeout=600)
    if p.returncode != expect:
        failures.append(f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stderr[-2000:]}")
    return p


def clear(store):
    for s in ("", "-wal", "-shm"):
        if os.path.exists(store + s):
            os.remove(store + s)


def same(a, b, what):
    if open(a, "rb").read() != open(b, "rb").read():
        failures.append(f"{what}: {a} differs from {b}")


lib = path("lib.toml")
run(["synth", "--modes", str(N), "--seed", "2", "--no-density", "-o", lib])
ref = path("reference.json")
run(["graph", lib, "--json", ref])

# --- kill -9 at several moments, then rerun ----------------------------------------------------
store = path("killed.sqlite")
t0 = time.perf_counter()
run(["graph", lib, "--store", path("timing.sqlite"), "--json", path("timing.json")])
full = time.perf_counter() - t0
for frac in (0.15, 0.5, 0.85):
    clear(store)
    p = subprocess.Popen([SY, "graph", lib, "--store", store, "--json", path("killed.json")],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(full * frac)
    p.send_signal(signal.SIGKILL)
    p.wait()
    # Killed before its outputs were renamed: none; after (or finished first): the complete one.
    if os.path.exists(path("killed.json")):
        same(ref, path("killed.json"), f"the output of a build killed at {frac:.2f}")
        os.remove(path("killed.json"))
    out = run(["graph", lib, "--store", store, "--json", path("after.json")]).stdout
    same(ref, path("after.json"), f"rerun after kill -9 at {frac:.2f} of the build")
    m = re.search(r"computed \d+ tubes and (\d+) pairs, read \d+ tubes and (\d+) pairs", out)
    if not m or int(m.group(1)) + int(m.group(2)) != N * N:
        failures.append(f"kill at {frac}: the rerun computed and read {m.groups() if m else out}")
    run(["store", "info", store, "--verify"])

# --- unusable stores: exit 7, a message, no output ---------------------------------------------
good = path("good.sqlite")
run(["graph", lib, "--store", good])


def refused(store_file, what, expect_text):
    out = path("refused.json")
    if os.path.exists(out):
        os.remove(out)
    p = run(["graph", lib, "--store", store_file, "--json", out], expect=7)
    if expect_text not in p.stderr:
        failures.append(f"{what}: the message does not say '{expect_text}': {p.stderr.strip()}")
    if os.path.exists(out):
        failures.append(f"{what}: an output was written")
    p = run(["graph", lib, "--store", store_file, "--rebuild-store", "--json", out])
    same(ref, out, f"{what}, rebuilt")


with open(path("text.sqlite"), "w") as f:
    f.write("this is not a database\n" * 100)
refused(path("text.sqlite"), "a text file", "not a SQLite database")

foreign = path("foreign.sqlite")
db = sqlite3.connect(foreign)
db.execute("CREATE TABLE t(x)")
db.commit()
db.close()
refused(foreign, "another application's database", "another application")

flipped = path("flipped.sqlite")
shutil.copy(good, flipped)
db = sqlite3.connect(flipped)
settings, a, b, data = db.execute("SELECT settings, from_mode, to_mode, data FROM pairs LIMIT 1 OFFSET 7").fetchone()
data = bytearray(data)
data[len(data) // 2] ^= 0x04
db.execute("UPDATE pairs SET data = ? WHERE settings = ? AND from_mode = ? AND to_mode = ?", (bytes(data), settings, a, b))
db.commit()
db.close()
refused(flipped, "a flipped bit in a pair row", "checksum")

moved = path("moved.sqlite")
shutil.copy(good, moved)
db = sqlite3.connect(moved)
rows = db.execute("SELECT settings, from_mode, to_mode, data FROM pairs LIMIT 2").fetchall()
db.execute("UPDATE pairs SET data = ? WHERE settings = ? AND from_mode = ? AND to_mode = ?", (rows[1][3],) + rows[0][:3])
db.commit()
db.close()
refused(moved, "a pair row under another key", "checksum")

truncated = path("truncated.sqlite")
shutil.copy(good, truncated)
with open(truncated, "r+b") as f:
    f.truncate(os.path.getsize(truncated) // 2)
p = subprocess.run([SY, "graph", lib, "--store", truncated, "--json", path("trunc.json")], capture_output=True, text=True)
if p.returncode == 0:
    same(ref, path("trunc.json"), "a truncated store (SQLite may read it as missing rows)")
elif p.returncode != 7:
    failures.append(f"a truncated store: exit {p.returncode}\n{p.stderr[-2000:]}")

with open(path("text2.sqlite"), "w") as f:
    f.write("this is not a database either\n" * 100)
run(["store", "info", path("text2.sqlite")], expect=7)
run(["store", "info", path("missing.sqlite")], expect=7)
run(["graph", lib, "--store", lib], expect=2)  # the library itself

# --- concurrent builds and a reader --------------------------------------------------------------
shared = path("shared.sqlite")
procs = [subprocess.Popen([SY, "graph", lib, "--store", shared, "--json", path(f"c{k}.json")], stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True) for k in range(2)]
time.sleep(full * 0.3)
info = subprocess.run([SY, "store", "info", shared], capture_output=True, text=True)
if info.returncode != 0:
    failures.append(f"store info during a build: exit {info.returncode}: {info.stderr}")
for k, p in enumerate(procs):
    _, err = p.communicate(timeout=600)
    if p.returncode != 0:
        failures.append(f"concurrent build {k}: exit {p.returncode}: {err[-2000:]}")
    else:
        same(ref, path(f"c{k}.json"), f"concurrent build {k}")

# --- two processes creating one new store at once (the switch to WAL races) -------------------
tiny = path("tiny.toml")
run(["synth", "--modes", "3", "--seed", "1", "--no-density", "-o", tiny])
for rnd in range(12):
    fresh = path("fresh.sqlite")
    clear(fresh)
    procs = [subprocess.Popen([SY, "graph", tiny, "--store", fresh], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    for k, p in enumerate(procs):
        _, err = p.communicate(timeout=600)
        if p.returncode != 0:
            failures.append(f"new store, round {rnd}, build {k}: exit {p.returncode}: {err[-2000:]}")

# --- gc: a library that lost a mode ---------------------------------------------------------------
text = open(lib).read()
parts = re.split(r"(?m)^(?=# ---- mode )", text)
smaller = path("lib.toml")  # the same root label: the library file changed
open(smaller, "w").write(parts[0] + "".join(parts[1:-1]))
run(["graph", smaller, "--store", shared])
p = run(["store", "gc", shared])
want = f"deleted 1 tubes, {2 * N - 1} pairs, 1 modes, 0 settings"
if want not in p.stdout:
    failures.append(f"gc: expected '{want}', got {p.stdout.strip()}")
out = run(["graph", smaller, "--store", shared, "--json", path("after-gc.json")]).stdout
if "computed 0 tubes and 0 pairs" not in out:
    failures.append(f"after gc: {out}")
run(["graph", smaller, "--json", path("after-gc-ref.json")])
same(path("after-gc-ref.json"), path("after-gc.json"), "after gc")

for f in failures:
    print("FAIL:", f)
print(f"store_cli: {len(failures)} failures")
sys.exit(1 if failures else 0)
