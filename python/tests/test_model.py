"""From a plant to modes in Python: regulator_mode against the hand-written mode of the same
plant (examples/three-modes.toml), lqr against the double integrator's closed form and the
Riccati equation evaluated in numpy, place_poles against numpy's eigenvalues, PlantError."""

import math

import numpy as np
import pytest

import switchyard as sy
from conftest import SOURCE_DIR, THREE_MODES

DOUBLE_INTEGRATOR_A = np.array([[0.0, 1.0], [0.0, 0.0]])
DOUBLE_INTEGRATOR_B = np.array([[0.0], [1.0]])


def hold_from_plant(K, **overrides):
    args = dict(
        name="hold", states=["p", "v"], references=sy.Box([-math.inf], [math.inf]),
        equilibrium_map=np.array([[1.0], [0.0]]), tracked=["p", "v"],
        initial=sy.ProductSet(2).add([0, 1], sy.Ball([0.0, 0.0], 4.0, sy.Boundary.Open)),
        constraints=sy.ProductSet(2).add([1], sy.Box([-6.0], [6.0], sy.Boundary.Open)),
        E=np.array([[0.0], [1.0]]), disturbance=sy.Box([-0.05], [0.05]))
    args.update(overrides)
    return sy.regulator_mode(DOUBLE_INTEGRATOR_A, DOUBLE_INTEGRATOR_B, K, **args)


def test_regulator_mode_gives_the_hand_written_mode():
    reg = hold_from_plant(np.array([[1.0, 2.0]]))
    written = sy.load_library(THREE_MODES).mode("hold")
    m = reg.mode
    np.testing.assert_array_equal(m.A, written.A)
    np.testing.assert_array_equal(m.B, written.B)
    assert len(m.disturbance) == len(written.disturbance) == 1
    np.testing.assert_array_equal(m.disturbance[0][1].center, written.disturbance[0][1].center)
    np.testing.assert_array_equal(m.disturbance[0][1].generators, written.disturbance[0][1].generators)
    np.testing.assert_array_equal(m.equilibrium_map, written.equilibrium_map)
    np.testing.assert_array_equal(m.initial_shift, written.initial_shift)
    assert m.tracked == written.tracked
    # A - BK is exact here: no rounding to carry, and the computed feed-forward is zero.
    assert reg.closed_loop_rounding == 0.0 and reg.equilibrium_residual == 0.0
    np.testing.assert_array_equal(reg.closed_loop, [[0.0, 1.0], [-1.0, -2.0]])
    offset, fmap = reg.feedforward
    np.testing.assert_array_equal(offset, [0.0])
    np.testing.assert_array_equal(fmap, [[0.0]])
    assert reg.hurwitz["status"] == "proven"
    assert reg.report
    # The mode works in a library and a graph like the written one.
    lib = sy.Library(["p", "v"], [m], step=0.05, horizon=60.0)
    assert sy.build_graph(lib).to_json()


def test_regulator_mode_refuses_what_cannot_give_a_mode():
    with pytest.raises(sy.PlantError, match="Hurwitz") as e:
        hold_from_plant(np.array([[-1.0, 2.0]]))  # A - BK has a positive eigenvalue
    assert e.value.field == "K"
    with pytest.raises(sy.PlantError) as e:
        hold_from_plant(np.array([[1.0, 2.0, 3.0]]))
    assert e.value.field == "K"
    with pytest.raises(sy.PlantError) as e:
        hold_from_plant(np.array([[1.0, 2.0]]), E=None)  # a disturbance without its input matrix
    assert e.value.field == "E"
    assert issubclass(sy.PlantError, ValueError)


def test_lqr_double_integrator_closed_form_and_riccati_residual():
    # Q = I, R = 1: K = [1, sqrt(3)], P = [[sqrt(3), 1], [1, sqrt(3)]] (the textbook closed form).
    res = sy.lqr(DOUBLE_INTEGRATOR_A, DOUBLE_INTEGRATOR_B, np.eye(2), np.eye(1))
    np.testing.assert_allclose(res.K, [[1.0, math.sqrt(3.0)]], rtol=0, atol=1e-12)
    np.testing.assert_allclose(res.P, [[math.sqrt(3.0), 1.0], [1.0, math.sqrt(3.0)]], rtol=0, atol=1e-12)
    assert res.closed_loop["status"] == "proven"
    rng = np.random.default_rng(7)
    for _ in range(20):
        n, m = rng.integers(2, 6), rng.integers(1, 3)
        A, B = rng.normal(size=(n, n)), rng.normal(size=(n, m))
        Q, R = np.eye(n), np.eye(m) * rng.uniform(0.5, 2.0)
        r = sy.lqr(A, B, Q, R)
        P = r.P
        residual = A.T @ P + P @ A - P @ B @ np.linalg.solve(R, B.T @ P) + Q  # in numpy, not the C++ code's
        assert np.linalg.norm(residual) <= 1e-8 * max(1.0, np.linalg.norm(P))
        np.testing.assert_allclose(r.K, np.linalg.solve(R, B.T @ P), rtol=1e-9, atol=1e-9)
        assert np.max(np.linalg.eigvals(A - B @ r.K).real) < 0
    with pytest.raises(ValueError):
        sy.lqr(DOUBLE_INTEGRATOR_A, DOUBLE_INTEGRATOR_B, -np.eye(2), np.eye(1))  # Q not PSD


def test_place_poles_against_numpy_eigenvalues():
    K = sy.place_poles(DOUBLE_INTEGRATOR_A, DOUBLE_INTEGRATOR_B, [-1.0, -2.0])
    np.testing.assert_allclose(sorted(np.linalg.eigvals(DOUBLE_INTEGRATOR_A - DOUBLE_INTEGRATOR_B @ K).real), [-2.0, -1.0], atol=1e-12)
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, -2.0, 0.5]])
    B = np.array([[0.0], [0.0], [1.0]])
    poles = [-1.0 + 1.0j, -1.0 - 1.0j, -3.0]
    K = sy.place_poles(A, B, poles)
    eig = np.linalg.eigvals(A - B @ K)
    np.testing.assert_allclose(sorted(eig, key=lambda z: (z.real, z.imag)), sorted(poles, key=lambda z: (z.real, z.imag)), atol=1e-9)
    with pytest.raises(ValueError, match="conjugate"):
        sy.place_poles(A, B, [-1.0 + 1.0j, -1.0 + 1.0j, -3.0])


def test_the_python_block_of_docs_modelling_runs():
    # docs/modelling.md, "From Python": the block as written, run here.
    text = (SOURCE_DIR / "docs" / "modelling.md").read_text()
    start = text.index("**From Python**")
    block = text[text.index("```python\n", start) + len("```python\n"):text.index("```\n", text.index("```python\n", start) + 10)]
    scope = {}
    exec(compile(block, "docs/modelling.md", "exec"), scope)
    hold = scope["hold"]
    assert isinstance(hold, sy.SetpointMode) and hold.name == "hold"
    # A - BK with the LQR gain [1, sqrt(3)]: the closed form's poles, both with negative real part.
    assert np.all(np.linalg.eigvals(hold.A).real < 0)
    np.testing.assert_allclose(hold.A, [[0.0, 1.0], [-1.0, -math.sqrt(3.0)]], atol=1e-12)
