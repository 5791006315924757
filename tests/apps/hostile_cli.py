#!/usr/bin/env python3
"""The switchyard command line run as a hostile or careless user would (issue: hardening).

Generated bad flag values and paths for every subcommand, signals in the middle of a write,
write errors, outputs that are inputs. Each case must end with a documented exit code, never
with a signal, "internal error" or a crash; leave no temporary file; change no input; and leave
no output when it fails.

usage: hostile_cli.py SWITCHYARD EXAMPLE_LIBRARY WORK_DIR [--quick]
"""
import hashlib
import itertools
import json
import os
import random
import signal
import stat
import subprocess
import sys
import time

SY, EXAMPLE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
QUICK = "--quick" in sys.argv
DOCUMENTED = {0, 1, 2, 3, 4, 5, 6, 7}
failures = []
cases = 0
failed_cases = 0


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def temporaries(folder):
    return [n for n in os.listdir(folder) if ".tmp" in n and n.startswith(".")]


def run(args, expect=None, timeout=120, preexec=None, label=None):
    """Runs switchyard; checks the exit code is documented (or `expect`) and no crash."""
    global cases, failed_cases
    cases += 1
    before = len(failures)
    p = subprocess.run([SY] + args, capture_output=True, text=True, timeout=timeout, preexec_fn=preexec)
    name = label or " ".join(args)[:160]
    if p.returncode < 0:
        failures.append(f"{name}: killed by signal {-p.returncode}\n{p.stderr[-2000:]}")
    elif p.returncode not in DOCUMENTED:
        failures.append(f"{name}: exit {p.returncode} is not documented\n{p.stderr[-2000:]}")
    elif expect is not None and p.returncode not in (expect if isinstance(expect, set) else {expect}):
        failures.append(f"{name}: exit {p.returncode}, expected {expect}\n{p.stderr[-2000:]}")
    if "internal error" in p.stderr:
        failures.append(f"{name}: internal error\n{p.stderr[-2000:]}")
    if p.returncode not in (0, 4, 5, 6) and not p.stderr.strip():
        failures.append(f"{name}: exit {p.returncode} without a message")
    if len(p.stderr) > 20000:
        failures.append(f"{name}: a {len(p.stderr)}-byte message")
    failed_cases += len(failures) > before
    return p


def check_no_temporaries(where, label):
    global cases, failed_cases
    cases += 1
    left = temporaries(where)
    if left:
        failed_cases += 1
        failures.append(f"{label}: temporary files left behind: {left}")
        for n in left:
            os.remove(os.path.join(where, n))


def note(message):
    """A failed check outside run(): counted as one failed case."""
    global cases, failed_cases
    cases += 1
    failed_cases += 1
    failures.append(message)


def bad_numbers():
    values = ["nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e308", "-1e308", "1e309", "0", "-0", "1e-300",
              "4.9e-324", "", "abc", "1,2,3", "0x10", "--", " 1", "1e", "9" * 400]
    return values


def test_flags():
    lib = os.path.join(WORK, "lib.toml")
    with open(EXAMPLE) as src, open(lib, "w") as dst:
        dst.write(src.read())
    before = digest(lib)
    numeric = {
        "graph": ["--step", "--horizon", "--pair-horizon", "--max-order"],
        "check": ["--step", "--horizon", "--max-order"],
        "plan": ["--from-ref", "--to-ref", "--step", "--pair-horizon"],
        "simulate": ["--from-ref", "--x0", "--samples", "--seed"],
        "sweep": ["--grid", "--extent", "--step"],
        "synth": ["--modes", "--seed", "--channels", "--disturbance"],
    }
    base = {
        "graph": [lib],
        "check": [lib],
        "plan": [lib, "--from", "hold", "--to", "fast"],
        "simulate": [lib, "--from", "hold", "--to", "fast"],
        "sweep": [lib, "--from", "cruise", "--to", "fast", "--grid", "3"],
        "synth": ["--modes", "3", "--no-density", "-o", os.path.join(WORK, "synth.toml")],
    }
    values = bad_numbers()
    if QUICK:
        values = values[:12]
    for cmd, flags in numeric.items():
        for flag, v in itertools.product(flags, values):
            args = [cmd] + base[cmd] + [f"{flag}={v}"]
            # A value that is valid (e.g. --step=1e-300 is a number > 0) may be refused by a
            # limit (exit 2) or accepted; only documented codes and no crash are asked here.
            run(args, timeout=120)
    # Every NaN and infinity where a finite number is expected is a usage error.
    for cmd, flag in [("plan", "--from-ref"), ("simulate", "--x0"), ("graph", "--step"), ("graph", "--horizon"),
                      ("sweep", "--extent"), ("synth", "--disturbance")]:
        for v in ["nan", "inf", "-inf"]:
            value = f"{v},0" if flag == "--x0" else v
            run([cmd] + base[cmd] + [f"{flag}={value}"], expect=2)
    run(["graph", lib, "--max-order=1"], expect=2)
    run(["graph", lib, "--step=1e-300"], expect=2)
    run(["graph", lib, "--horizon=1e300"], expect=2)
    run(["bogus"], expect=2)
    run([], expect=2)
    run(["graph"], expect=2)
    run(["graph", lib, "--unknown-flag"], expect=2)
    run(["--version"], expect=0)
    if digest(lib) != before:
        note("the library file changed")
    check_no_temporaries(WORK, "flags")


def test_paths():
    lib = os.path.join(WORK, "lib.toml")
    before = digest(lib)
    d = os.path.join(WORK, "paths")
    os.makedirs(d, exist_ok=True)
    fifo = os.path.join(d, "fifo")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    link_to_lib = os.path.join(d, "link-to-lib.toml")
    hard_to_lib = os.path.join(d, "hard-to-lib.toml")
    loop = os.path.join(d, "loop")
    dangling = os.path.join(d, "dangling")
    for p in (link_to_lib, hard_to_lib, loop, dangling):
        if os.path.lexists(p):
            os.remove(p)
    os.symlink(lib, link_to_lib)
    os.link(lib, hard_to_lib)
    os.symlink(loop, loop)
    os.symlink(os.path.join(d, "nowhere", "x"), dangling)
    refused_outputs = [lib, link_to_lib, hard_to_lib, d, fifo, "/dev/null", "/dev/full", "/dev/zero", loop, dangling,
                       os.path.join(d, "no-such-folder", "x.json"), "/proc/self/mem", ""]
    for out in refused_outputs:
        for flag in ["--json", "--dot"]:
            p = run(["graph", lib, flag, out], expect=2, label=f"graph {flag} {out}")
            if digest(lib) != before:
                note(f"graph {flag} {out}: the library changed")
        run(["plan", lib, "--from", "hold", "--to", "fast", "--json", out], expect=2)
        run(["sweep", lib, "--from", "cruise", "--to", "fast", "--grid", "2", "--csv", out], expect=2)
        run(["simulate", lib, "--from", "hold", "--to", "fast", "--csv", out], expect=2)
    # The same output twice, and two outputs to standard output.
    same = os.path.join(d, "same.json")
    run(["graph", lib, "--json", same, "--dot", same], expect=2)
    run(["graph", lib, "--json", "-", "--dot", "-"], expect=2)
    if os.path.exists(same):
        note("graph --json X --dot X wrote X")
    # One good output and one refused one: nothing is written.
    good = os.path.join(d, "good.json")
    run(["graph", lib, "--json", good, "--dot", os.path.join(d, "nowhere", "x.dot")], expect=2)
    if os.path.exists(good):
        note("--json good --dot bad left good.json")
    # Bad libraries: a directory, devices, a FIFO, a missing file, a huge file, a BOM, a link loop.
    big = os.path.join(d, "big.toml")
    with open(big, "wb") as f:
        f.truncate((256 << 20) + 1)
    bom = os.path.join(d, "bom.toml")
    with open(EXAMPLE, "rb") as src, open(bom, "wb") as dst:
        dst.write(b"\xef\xbb\xbf" + src.read())
    for bad in [d, "/dev/zero", "/dev/null", fifo, os.path.join(d, "missing.toml"), big, loop, dangling, ""]:
        p = run(["check", bad], expect=3, timeout=30, label=f"check {bad}")
        if bad and bad not in p.stderr:
            note(f"check {bad}: the message does not name the file: {p.stderr[:300]}")
    run(["check", bom], expect=0)
    os.remove(big)
    check_no_temporaries(d, "paths")
    check_no_temporaries(WORK, "paths")


def test_resources():
    """Work beyond the documented limits is refused before it starts, with a message."""
    d = os.path.join(WORK, "resources")
    os.makedirs(d, exist_ok=True)
    k = 300
    states = ", ".join(f'"x{i}"' for i in range(k))
    rows = ", ".join("[" + ", ".join("-1.0" if i == j else "0.0" for j in range(k)) + "]" for i in range(k))
    emap = ", ".join("[1.0]" if i == 0 else "[0.0]" for i in range(k))
    zeros = ", ".join("0.0" for _ in range(k))
    ones = ", ".join("1.0" for _ in range(k))
    big = os.path.join(d, "big-mode.toml")
    with open(big, "w") as f:
        f.write(f"format = 1\nstates = [{states}]\n[[mode]]\nname = \"m\"\ntracked = [{states}]\n"
                f"references = {{ lower = [-1.0], upper = [1.0] }}\nequilibrium = {{ map = [{emap}] }}\n"
                f"dynamics = {{ A = [{rows}] }}\n[mode.initial]\nshift = \"equilibrium\"\n[[mode.initial.block]]\n"
                f"coords = [{states}]\ntype = \"box\"\nlower = [{zeros}]\nupper = [{ones}]\n")
    t0 = time.time()
    p = run(["check", big], expect=3, timeout=120, label="check a 300-state mode")
    if time.time() - t0 > 30:
        note(f"a 300-state mode took {time.time() - t0:.1f} s to be refused")
    if "limit" not in p.stderr:
        note(f"a 300-state mode: the message does not name the limit: {p.stderr[:300]}")
    run(["graph", EXAMPLE, "--horizon=1e6"], expect=2, timeout=30)
    run(["graph", EXAMPLE, "--step=1e-9"], expect=2, timeout=30)


def test_tampered_plan():
    """export --plan trusts a plan file only as far as the library's graph proves it."""
    d = os.path.join(WORK, "plan")
    os.makedirs(d, exist_ok=True)
    plan = os.path.join(d, "plan.json")
    run(["plan", EXAMPLE, "--from", "hold", "--to", "fast", "--from-ref=0", "--json", plan], expect=0)
    with open(plan) as f:
        doc = json.load(f)
    run(["export", EXAMPLE, "--plan", plan, "--lang", "guards", "-o", os.path.join(d, "good")], expect=0)
    early = json.loads(json.dumps(doc))
    for w in early["switches"]:
        w["entry_time"] = [0.0, 0.0]
    early_path = os.path.join(d, "early.json")
    with open(early_path, "w") as f:
        json.dump(early, f)
    run(["export", EXAMPLE, "--plan", early_path, "--lang", "guards", "-o", os.path.join(d, "early")], expect=0)
    good = open(os.path.join(d, "good", "sy_guards.guards")).read()
    got = open(os.path.join(d, "early", "sy_guards.guards")).read()
    if good != got:
        note("export --plan took entry times from a tampered plan file instead of the graph")
    far = json.loads(json.dumps(doc))
    far["references"][-1]["r"] = [100.0]
    far_path = os.path.join(d, "far.json")
    with open(far_path, "w") as f:
        json.dump(far, f)
    p = run(["export", EXAMPLE, "--plan", far_path, "--lang", "guards", "-o", os.path.join(d, "far")], expect=2)
    if "not a proven transition" not in p.stderr:
        note(f"export --plan with an unproven reference: {p.stderr[:300]}")


def test_permissions_and_write_errors():
    lib = os.path.join(WORK, "lib.toml")
    d = os.path.join(WORK, "perm")
    os.makedirs(d, exist_ok=True)
    for mode in (0o444, 0o640, 0o600, 0o755):
        out = os.path.join(d, f"out-{mode:o}.json")
        with open(out, "w") as f:
            f.write("old")
        os.chmod(out, mode)
        run(["graph", lib, "--json", out], expect=0)
        got = stat.S_IMODE(os.stat(out).st_mode)
        if got != mode:
            note(f"a replaced file of mode {mode:o} came back {got:o}")
    # Through a link: the link stays, its target is replaced.
    target = os.path.join(d, "target.json")
    link = os.path.join(d, "link.json")
    with open(target, "w") as f:
        f.write("old")
    if os.path.lexists(link):
        os.remove(link)
    os.symlink(target, link)
    run(["graph", lib, "--json", link], expect=0)
    if not os.path.islink(link) or open(target).read() == "old":
        note("an output through a symbolic link did not replace the link's target")
    # A file-size limit: the write fails with the OS reason, nothing is left.
    out = os.path.join(d, "limited.json")
    if os.path.exists(out):
        os.remove(out)
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (2000, 2000))

    p = run(["graph", lib, "--json", out], expect=1, preexec=limit, label="graph --json under a 2000-byte file limit")
    if "File too large" not in p.stderr:
        note(f"a write error does not give the OS reason: {p.stderr[:300]}")
    if os.path.exists(out):
        note("a failed write left its output")
    check_no_temporaries(d, "permissions")


def test_signals():
    d = os.path.join(WORK, "signals")
    os.makedirs(d, exist_ok=True)
    lib = os.path.join(d, "synth.toml")
    modes = "40" if QUICK else "80"
    subprocess.run([SY, "synth", "--modes", modes, "--seed", "2", "--no-density", "-o", lib], check=True, capture_output=True)
    rng = random.Random(7)
    sigs = [signal.SIGINT, signal.SIGTERM, signal.SIGHUP] * (2 if QUICK else 4)
    global cases, failed_cases
    for sig in sigs:
        cases += 1
        before = len(failures)
        out = os.path.join(d, "big.json")
        with open(out, "w") as f:
            f.write("previous")
        p = subprocess.Popen([SY, "graph", lib, "--json", out, "--dot", os.path.join(d, "big.dot")],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        # Wait until the temporary file exists (the analysis or the write is under way), then
        # a little longer, at random, so that some signals land in the middle of the write.
        deadline = time.time() + 60
        while time.time() < deadline and not temporaries(d) and p.poll() is None:
            time.sleep(0.005)
        time.sleep(rng.uniform(0.0, 0.6))
        if p.poll() is None:
            p.send_signal(sig)
        p.wait(timeout=120)
        left = temporaries(d)
        if left:
            failures.append(f"signal {sig.name}: temporary files left: {left}")
            for n in left:
                os.remove(os.path.join(d, n))
        # A signal may land after the outputs were renamed: then the new output must be whole.
        with open(out) as f:
            text = f.read()
        if text != "previous":
            try:
                complete = "modes" in json.loads(text)
            except ValueError:
                complete = False
            if not complete:
                failures.append(f"signal {sig.name}: the output holds neither the previous nor a complete new graph")
        if p.returncode not in (-sig, 0):
            failures.append(f"signal {sig.name}: exit {p.returncode}")
        failed_cases += len(failures) > before


def main():
    os.makedirs(WORK, exist_ok=True)
    test_flags()
    test_paths()
    test_resources()
    test_tampered_plan()
    test_permissions_and_write_errors()
    test_signals()
    for f in failures:
        print("FAIL:", f)
    print(f"hostile_cli: {cases - failed_cases} passed, {failed_cases} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
