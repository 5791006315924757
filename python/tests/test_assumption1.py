"""Assumption 1 from Python: assumption1(lib) equals the graph JSON's modes entries (the command
line's `switchyard graph --json`), the vehicle case of issue 15 is proven only below its
constraint, and a simulated run from a reference inside the proven part stays in X (an
independent check: Odeint on the mode's error dynamics)."""

import numpy as np
import pytest

import switchyard as sy
from conftest import SOURCE_DIR, THREE_MODES, read_json

VEHICLE = SOURCE_DIR / "tests" / "apps" / "vehicle-fwd.toml"


@pytest.mark.parametrize("path", [THREE_MODES, VEHICLE])
def test_assumption1_equals_the_graph_json(cli, out_dir, path):
    lib = sy.load_library(path)
    got = sy.assumption1(lib)
    cli("graph", path, "--json", out_dir / "a1.json")
    modes = read_json(out_dir / "a1.json")["modes"]
    assert list(got) == [m["name"] for m in modes]
    for m in modes:
        assert got[m["name"]] == m["assumption1"]
        assert sy.assumption1(lib, m["name"]) == {m["name"]: m["assumption1"]}
    # Python's graph carries the same entries.
    assert sy.build_graph(lib).modes == modes


def test_the_vehicle_case_is_proven_only_below_its_constraint():
    lib = sy.load_library(VEHICLE)
    fwd = sy.assumption1(lib, "fwd")["fwd"]
    assert fwd["verdict"] == "proven-on-part"
    upper = fwd["references"]["upper"][0]
    # The constraint is v < 5 and S_fwd(r) reaches r + 0.5: nothing at or above 4.5 can be proven.
    assert 4.0 < upper <= 4.5
    assert "v (x[1]) < 5" in fwd["reason"] and "largest box found" in fwd["reason"]
    # A plan may not end beyond the proven part; inside it, it may.
    g = sy.build_graph(lib)
    refused = sy.plan(g, "stop", "fwd", target_ref=[6.0])
    assert not refused["found"]
    ok = sy.plan(g, "fwd", "fwd", start_ref=[4.0])
    assert ok["found"]
    run = sy.simulate(g, ok, output_step=0.01)
    assert run.completed and run.violation_time is None
    assert np.all(run.states[:, 1] < 5.0)


def test_assumption1_errors():
    lib = sy.load_library(THREE_MODES)
    with pytest.raises(ValueError, match="nope"):
        sy.assumption1(lib, "nope")
    with pytest.raises(ValueError):
        sy.assumption1(lib, step=1e-300)
    # the overrides are validated as build_graph's and explain's are (one implementation)
    with pytest.raises(ValueError, match="step"):
        sy.assumption1(lib, step=-1.0)
    with pytest.raises(ValueError, match="horizon"):
        sy.assumption1(lib, horizon=float("nan"))
