"""Libraries from Python: loading, the fields as numpy arrays, a library built in numpy that
equals the file it mirrors, save/load round trips, and the loader's errors with the command
line's messages."""

import math

import numpy as np
import pytest

import switchyard as sy
from conftest import SOURCE_DIR, THREE_MODES


def three_modes_in_numpy():
    """examples/three-modes.toml, field by field."""
    states = ["p", "v"]
    hold = sy.SetpointMode(
        name="hold", states=states, references=sy.Box([-np.inf], [np.inf]),
        equilibrium_map=np.array([[1.0], [0.0]]), tracked=["p", "v"],
        A=np.array([[0.0, 1.0], [-1.0, -2.0]]), B=np.array([[0.0], [1.0]]),
        disturbance=sy.Box([-0.05], [0.05]),
        initial=sy.ProductSet(2).add([0, 1], sy.Ball([0.0, 0.0], 4.0, sy.Boundary.Open)),
        initial_shift="equilibrium",
        constraints=sy.ProductSet(2).add([1], sy.Box([-6.0], [6.0], sy.Boundary.Open)))
    cruise = sy.SetpointMode(
        name="cruise", states=states, references=sy.Box([-3.0], [3.0]),
        equilibrium_map=np.array([[0.0], [1.0]]), tracked=["v"], A=[[-1.0]], B=[[1.0]],
        disturbance=[(2.0, sy.Box([-0.1], [0.1])), (math.inf, sy.Zonotope([0.0], [[0.05]]))],
        initial=sy.ProductSet(2).add([1], sy.Box([-3.5], [3.5], sy.Boundary.Open)), initial_shift="fixed",
        constraints=sy.ProductSet(2).add([1], sy.HPolytope([[1.0], [-1.0]], [6.0, 6.0], sy.Boundary.Open)))
    fast = sy.SetpointMode(
        name="fast", states=states, references=sy.Box([2.0], [4.0]),
        equilibrium_map=np.array([[0.0], [1.0]]), tracked=[1], A=[[-0.8]], B=[[1.0]],
        disturbance=sy.Box([-0.05], [0.05]),
        initial=sy.ProductSet(2).add([1], sy.Box([1.5], [4.5], sy.Boundary.Open)), initial_shift="fixed",
        constraints=sy.ProductSet(2).add([1], sy.Box([1.0], [6.0], sy.Boundary.Open)))
    return sy.Library(states, [hold, cruise, fast], name="three modes on a line",
                      description="A one-axis version of the paper's hover / cruise / ascend modes.",
                      step=0.05, horizon=60.0, max_order=10)


def test_load_and_fields():
    lib = sy.load_library(THREE_MODES)
    assert lib.states == ["p", "v"]
    assert lib.modes == ["hold", "cruise", "fast"]
    assert len(lib) == 3 and lib.step == 0.05 and lib.horizon == 60.0 and lib.pair_horizon == math.inf
    hold = lib.mode("hold")
    np.testing.assert_array_equal(hold.A, [[0, 1], [-1, -2]])
    np.testing.assert_array_equal(hold.equilibrium_map, [[1], [0]])
    np.testing.assert_array_equal(hold.initial_shift, hold.equilibrium_map)
    np.testing.assert_array_equal(hold.equilibrium([2.5]), [2.5, 0])
    assert hold.tracked == [0, 1]
    assert hold.references.lower[0] == -math.inf
    (coords, ball), = hold.initial.blocks
    assert coords == [0, 1] and isinstance(ball, sy.Ball) and ball.radius == 4.0
    until, w = lib.mode("cruise").disturbance[0]
    assert until == 2.0 and isinstance(w, sy.Zonotope)
    with pytest.raises(ValueError, match="cruise"):
        lib.mode("nope")


def test_library_built_in_numpy_equals_the_file():
    assert three_modes_in_numpy().to_toml() == sy.load_library(THREE_MODES).to_toml()


def test_save_load_round_trip(tmp_path):
    lib = three_modes_in_numpy()
    path = tmp_path / "lib.toml"
    lib.save(path)
    again = sy.load_library(path)
    assert again.to_toml() == lib.to_toml()
    np.testing.assert_array_equal(again.mode("hold").A, lib.mode("hold").A)
    assert sy.load_library_from_string(lib.to_toml()).modes == lib.modes


def test_invalid_modes_and_libraries():
    lib = three_modes_in_numpy()
    hold = lib.mode("hold")
    with pytest.raises(ValueError, match="Hurwitz"):
        sy.SetpointMode(name="bad", states=["p", "v"], references=sy.Box([-1.0], [1.0]), equilibrium_map=[[1.0], [0.0]],
                        tracked=["p", "v"], A=[[0.0, 1.0], [1.0, 0.0]], B=[[0.0], [1.0]],
                        initial=sy.ProductSet(2).add([0, 1], sy.Ball([0.0, 0.0], 1.0)))
    with pytest.raises(ValueError, match='"q" is not a state'):
        sy.SetpointMode(name="bad", states=["p", "v"], references=sy.Box([-1.0], [1.0]), equilibrium_map=[[1.0], [0.0]],
                        tracked=["q"], A=[[-1.0]], B=[[1.0]], initial=sy.ProductSet(2))
    with pytest.raises(ValueError, match="initial_shift"):
        sy.SetpointMode(name="bad", states=["p", "v"], references=sy.Box([-1.0], [1.0]), equilibrium_map=[[1.0], [0.0]],
                        tracked=["p", "v"], A=[[-1.0, 0], [0, -1.0]], B=[[0.0], [1.0]], initial_shift="moving",
                        initial=sy.ProductSet(2).add([0, 1], sy.Ball([0.0, 0.0], 1.0)))
    with pytest.raises(ValueError, match="duplicate mode name hold"):
        sy.Library(["p", "v"], [hold, hold])
    with pytest.raises(ValueError, match="at least one mode"):
        sy.Library(["p", "v"], [])
    with pytest.raises(ValueError, match="step"):
        sy.Library(["p", "v"], [hold], step=-1.0)


def test_load_errors_have_the_command_lines_messages(cli):
    bad = sorted((SOURCE_DIR / "tests" / "apps" / "bad").glob("*.toml"))
    assert len(bad) > 20
    for f in bad:
        with pytest.raises(sy.LoadError) as e:
            sy.load_library(f)
        assert isinstance(e.value, ValueError)
        p = cli("check", f, expect=3)
        assert p.stderr == f"switchyard: {e.value}\n", f.name
        # The position is in the message and in the attributes (the message shortens a long field).
        assert str(e.value).startswith(f"{e.value.file}:{e.value.line}:{e.value.column}: ")
        assert e.value.line > 0 and e.value.field and e.value.expected
    with pytest.raises(sy.LoadError) as e:
        sy.load_library(SOURCE_DIR / "does-not-exist.toml")
    assert e.value.line == 0 and "does-not-exist.toml:0:0" in str(e.value)
