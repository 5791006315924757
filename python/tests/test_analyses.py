"""The analyses from Python against the command line on the same inputs: the graph JSON byte
for byte (helicopter and the example), plans, simulated runs, sweeps; Ctrl-C and the GIL; the
C++ errors."""

import csv
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import switchyard as sy
from conftest import HELICOPTER, THREE_MODES, read_json


@pytest.fixture(scope="module")
def heli():
    lib = sy.load_library(HELICOPTER)
    return lib, sy.build_graph(lib)


@pytest.fixture(scope="module")
def three():
    lib = sy.load_library(THREE_MODES)
    return lib, sy.build_graph(lib)


def test_helicopter_graph_json_equals_the_command_line_byte_for_byte(heli, cli, out_dir):
    _, g = heli
    ours, theirs = out_dir / "heli-python.json", out_dir / "heli-cli.json"
    g.to_json(ours)
    cli("graph", HELICOPTER, "--json", theirs)
    assert ours.read_bytes() == theirs.read_bytes()
    assert g.to_json() == theirs.read_text()
    j = read_json(theirs)
    assert g.transitions == j["transitions"] and g.rejected == j["rejected"]
    assert g.submodes == j["submodes"] and g.links == j["links"] and g.modes == j["modes"]
    assert len(g.transitions) > 0 and len(g.links) > 0


def test_example_graph_and_dot(three, cli, out_dir):
    lib, g = three
    cli("graph", THREE_MODES, "--json", out_dir / "three-cli.json", "--dot", out_dir / "three-cli.dot")
    assert g.to_json() == (out_dir / "three-cli.json").read_text()
    assert g.to_dot() == (out_dir / "three-cli.dot").read_text()
    # A library built in Python (here: the file's text) analyses to the same graph.
    again = sy.build_graph(sy.load_library_from_string(lib.to_toml()))
    assert again.to_json() == g.to_json()
    # The command line's flags as keyword arguments.
    cli("graph", THREE_MODES, "--json", out_dir / "three-step.json", "--step", "0.1")
    assert sy.build_graph(lib, step=0.1).to_json() == (out_dir / "three-step.json").read_text()
    assert set(g.timings) == {"tubes", "pairs", "graph"}


@pytest.mark.parametrize("args", [
    ("hover", "ascend", "switches", None, None),
    ("hover", "ascend", "time", [1.0, 2.0], None),
    ("cruise", "hover", "switches", None, None),  # no path
])
def test_helicopter_plans_equal_the_command_line(heli, cli, out_dir, args):
    _, g = heli
    start, target, cost, start_ref, target_ref = args
    cmd = ["plan", HELICOPTER, "--from", start, "--to", target, "--cost", cost, "--json", out_dir / "plan.json"]
    if start_ref:
        cmd.append("--from-ref=" + ",".join(map(str, start_ref)))
    p = sy.plan(g, start, target, cost=cost, start_ref=start_ref, target_ref=target_ref)
    cli(*cmd, expect=0 if p["found"] else 4)
    assert p == read_json(out_dir / "plan.json")


def test_simulate_equals_the_command_line(three, cli, out_dir):
    lib, g = three
    p = sy.plan(g, "hold", "fast", start_ref=[0.0])
    assert p["found"] and p["sequence"] == ["hold", "cruise", "fast"]
    run = sy.simulate(g, p)
    t, x = run
    cli("simulate", THREE_MODES, "--from", "hold", "--to", "fast", "--from-ref=0", "--csv", out_dir / "run.csv")
    with open(out_dir / "run.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(t)
    np.testing.assert_array_equal(t, [float(r["t"]) for r in rows])
    np.testing.assert_array_equal(x, [[float(r["p"]), float(r["v"])] for r in rows])
    assert [run.modes[s] for s in run.stage_of_sample] == [r["mode"] for r in rows]
    assert run.completed and len(run.switch_times) == 2
    # The switches happen when x enters the next initial set, within the plan's time bounds.
    for k, sw in enumerate(p["switches"]):
        lo, hi = sw["entry_time"]
        dwell = run.switch_times[k] - (run.switch_times[k - 1] if k else 0.0)
        assert lo - 1e-9 <= dwell <= hi + 1e-9
    # A given start state, inside S_hold(0); one outside is refused with the C++ message.
    run2 = sy.simulate(g, p, x0=[1.0, -0.5])
    assert run2.completed and np.array_equal(run2.states[0], [1.0, -0.5])
    with pytest.raises(ValueError, match="is not in S_hold"):
        sy.simulate(g, p, x0=[10.0, 0.0])
    edited = json.loads(json.dumps(p))
    edited["references"][1]["r"] = [0.0]
    with pytest.raises(ValueError, match="not one that plan\\(\\) returns"):
        sy.simulate(g, edited)


def test_sweep_equals_the_command_line(three, cli, out_dir):
    lib, _ = three
    for a, b, grid in (("cruise", "fast", 9), ("hold", "cruise", 7)):
        s = sy.sweep(lib, a, b, grid=grid)
        cli("sweep", THREE_MODES, "--from", a, "--to", b, "--grid", grid, "--csv", out_dir / "sweep.csv")
        with open(out_dir / "sweep.csv") as f:
            rows = list(csv.reader(f))[1:]
        assert s.from_refs.shape == (grid * grid, 1) and s.to_refs.shape == (grid * grid, 1)
        theirs = {(float(r[0]), float(r[1])): (r[2], float(r[3]), float(r[4])) for r in rows}
        ours = {(s.from_refs[k, 0], s.to_refs[k, 0]): k for k in range(len(s.verdicts))}
        assert set(ours) == set(theirs)
        for point, k in ours.items():
            verdict, lo, hi = theirs[point]
            assert s.verdicts[k] == verdict, point
            if verdict == "consistent":  # float32 bounds rounded outward around the double ones
                assert s.entry_lower[k] <= lo and s.entry_upper[k] >= hi
                assert s.entry_upper[k] == pytest.approx(hi, rel=1e-6, abs=1e-6)
        c = s.counts
        assert c["total"] == grid * grid == c["consistent"] + c["not_consistent"] + c["unknown"]
        assert c["consistent"] == int(np.sum(s.verdicts == "consistent")) > 0


def test_progress_callback(three):
    lib, _ = three
    seen = []
    sy.build_graph(lib, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (9, 9) and all(d <= t for d, t in seen)


@pytest.fixture(scope="module")
def large_library(cli, out_dir):
    path = out_dir / "synth400.toml"
    cli("synth", "--modes", 400, "--seed", 3, "--no-density", "-o", path)
    return sy.load_library(path)


def test_ctrl_c_interrupts_a_build_and_the_gil_is_released(large_library):
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sy.build_graph(large_library)  # 160 000 pairs: far more than a second of work
    finally:
        stop.set()
        counter.join()
        timer.cancel()
    elapsed = time.monotonic() - t0
    assert elapsed < 30, elapsed  # stopped between pairs, long before the end
    assert ticks[0] > 100  # the other Python thread ran while the build held no GIL
    # The module is usable afterwards.
    assert sy.build_graph(sy.load_library(THREE_MODES)).to_json()


def test_analysis_errors_keep_the_cpp_messages(three, heli):
    lib, g = three
    with pytest.raises(ValueError, match="nope") as e:
        sy.plan(g, "nope", "fast")
    assert "hold" in str(e.value)  # the names it knows
    with pytest.raises(ValueError, match="start_ref: mode hold has 1 reference components, 2 given"):
        sy.plan(g, "hold", "fast", start_ref=[0.0, 1.0])
    with pytest.raises(ValueError, match="cost must be"):
        sy.plan(g, "hold", "fast", cost="fastest")
    bad = sy.plan(g, "hold", "fast", start_ref=[0.0], target_ref=[9.0])
    assert not bad["found"] and bad["status"] == "bad-reference"
    with pytest.raises(ValueError, match="step"):
        sy.build_graph(lib, step=-1.0)
    with pytest.raises(ValueError, match="40\\^4 = 2.56e\\+06 reference pairs is more than 10\\^6"):
        sy.sweep(heli[0], "hover", "cruise", grid=40)
    with pytest.raises(ValueError, match="grid must be in"):
        sy.sweep(lib, "cruise", "fast", grid=0)
    with pytest.raises(sy.OutputError):
        g.to_json("/nonexistent-folder/graph.json")


def test_guards_and_c_code_equal_switchyard_export(heli, cli, out_dir):
    _, g = heli
    cli("export", HELICOPTER, "--graph", "--lang", "c", "-o", out_dir / "export-graph", "--name", "g")
    assert g.guards() == (out_dir / "export-graph" / "g.guards").read_text()
    code = g.guard_c_code(name="g")
    assert code["header"] == (out_dir / "export-graph" / "g.h").read_text()
    assert code["source"] == (out_dir / "export-graph" / "g.c").read_text()
    p = sy.plan(g, "hover", "ascend")
    with open(out_dir / "plan-for-export.json", "w") as f:
        json.dump(p, f)
    cli("plan", HELICOPTER, "--from", "hover", "--to", "ascend", "--json", out_dir / "plan-for-export.json")
    cli("export", HELICOPTER, "--plan", out_dir / "plan-for-export.json", "--lang", "guards", "-o", out_dir / "export-plan",
        "--name", "p")
    assert g.guards(p) == (out_dir / "export-plan" / "p.guards").read_text()


def test_synthetic_library_equals_switchyard_synth(cli, out_dir):
    cli("synth", "--modes", 12, "--seed", 5, "--no-density", "-o", out_dir / "synth12.toml")
    assert sy.synthetic_library(12, 5).to_toml() == (out_dir / "synth12.toml").read_text()


def test_ctrl_c_interrupts_a_sweep(source_dir):
    # 31^4 = 923,521 reference pairs of the helicopter at about a millisecond each: minutes of
    # work, so the interrupt lands during the sweep however fast the machine is.
    lib = sy.load_library(str(source_dir / "apps" / "helicopter" / "helicopter.toml"))
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sy.sweep(lib, "hover", "cruise", grid=31)
    finally:
        timer.cancel()
    assert time.monotonic() - t0 < 20


def slow_library():
    """Two 1-D modes where a's error decays at 1e-5 /s: entering S_b takes about 59,000 s, a
    few million integrator steps (max_step 0.01 s), many seconds of simulation on any machine."""
    st = ["x"]
    boxes = dict(references=sy.Box([0.0], [0.0]), equilibrium_map=np.array([[1.0]]), tracked=["x"], B=[[1.0]],
                 constraints=sy.ProductSet(1).add([0], sy.Box([-10.0], [10.0])))
    a = sy.SetpointMode(name="a", states=st, A=[[-1e-5]], initial=sy.ProductSet(1).add([0], sy.Box([-1.0], [1.0])), **boxes)
    b = sy.SetpointMode(name="b", states=st, A=[[-0.1]], initial=sy.ProductSet(1).add([0], sy.Box([-0.5], [0.5])), **boxes)
    return sy.Library(st, [a, b], step=50.0, horizon=2e5)


def test_ctrl_c_interrupts_a_simulation():
    g = sy.build_graph(slow_library())
    p = sy.plan(g, "a", "b", start_ref=[0.0], target_ref=[0.0])
    assert p["found"] and p["time_bound"] > 5e4
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sy.simulate(g, p, output_step=1000.0)
    finally:
        timer.cancel()
    assert time.monotonic() - t0 < 5  # stopped at an integrator step, not at the end
