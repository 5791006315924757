#!/usr/bin/env python3
"""Runs the car walk-through of docs/modelling.md ("A worked example: a car").

Every ```console block of that section is a sequence of `$ command` lines, each followed by
lines its output must contain, in order ("..." lines skip). Commands name `switchyard` and
`switchyard_car_tool`, which are replaced by the binaries given; they run in a fresh folder in
which `apps/` and `examples/` link to the source tree, so that files they write stay there.
Every ```cpp block of the section must appear, up to white space, in a source file of apps/car/
(the code the car tests compile and run).

  modelling_doc.py DOC SOURCE_DIR SWITCHYARD CAR_TOOL WORK_DIR [--quick]

--quick: `switchyard_car_tool write-library PATH` (minutes) copies apps/car/car.toml to PATH
instead and its output is not checked; without it the command runs and PATH must equal
apps/car/car.toml byte for byte.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys

SECTION = "## A worked example: a car"


def section(text):
    start = text.index(SECTION)
    nxt = text.find("\n## ", start + len(SECTION))
    return text[start:nxt if nxt >= 0 else len(text)]


def blocks(text, lang):
    return re.findall(r"```" + lang + r"\n(.*?)```", text, re.S)


def norm(s):
    return re.sub(r"\s+", "", s)


def main():
    doc, src, sy, tool, work = (os.path.abspath(a) for a in sys.argv[1:6])
    quick = "--quick" in sys.argv[6:]
    text = section(open(doc, encoding="utf-8").read())
    failures = []

    sources = ""
    for root, _, files in os.walk(os.path.join(src, "apps", "car")):
        for f in files:
            if f.endswith((".hpp", ".cpp")):
                sources += norm(open(os.path.join(root, f), encoding="utf-8").read())
    cpp = blocks(text, "cpp")
    for b in cpp:
        if norm(b) not in sources:
            failures.append("a ```cpp block is not in apps/car's sources:\n" + b)

    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for d in ("apps", "examples"):
        os.symlink(os.path.join(src, d), os.path.join(work, d))
    commands = 0
    for b in blocks(text, "console"):
        steps = []
        for line in b.splitlines():
            if line.startswith("$ "):
                steps.append([line[2:], []])
            elif steps and line.strip() and line.strip() != "...":
                steps[-1][1].append(line.strip())
        for cmd, expected in steps:
            argv = shlex.split(cmd)
            commands += 1
            if argv[:2] == ["switchyard_car_tool", "write-library"] and quick:
                shutil.copyfile(os.path.join(src, "apps", "car", "car.toml"), os.path.join(work, argv[2]))
                print(f"[quick] {cmd}: copied apps/car/car.toml")
                continue
            exe = {"switchyard": sy, "switchyard_car_tool": tool}.get(argv[0])
            if exe is None:
                failures.append(f"{cmd}: not a switchyard command")
                continue
            p = subprocess.run([exe] + argv[1:], cwd=work, capture_output=True, text=True)
            out = p.stdout + p.stderr
            print(f"$ {cmd}  (exit {p.returncode})")
            if p.returncode != 0:
                failures.append(f"{cmd}: exit {p.returncode}\n{out}")
                continue
            at = 0
            for e in expected:
                k = out.find(e, at)
                if k < 0:
                    failures.append(f"{cmd}: the output lacks (in order) the line\n  {e}\noutput:\n{out}")
                    break
                at = k + len(e)
            if argv[:2] == ["switchyard_car_tool", "write-library"]:
                if open(os.path.join(work, argv[2]), "rb").read() != open(os.path.join(src, "apps", "car", "car.toml"), "rb").read():
                    failures.append(f"{cmd}: the library written differs from apps/car/car.toml")
    if commands == 0 or not cpp:
        failures.append("the section has no commands or no code")
    for f in failures:
        print("FAIL:", f)
    print(f"{commands} commands, {len(cpp)} code blocks, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
