"""switchyard.plot: what each function draws, checked against independent computations (the
vertices of the drawn patches, an RK4 integration inside the drawn tube, the sweep's cells)
and in the rendered image (not blank; the set's colour where the set is)."""

import itertools
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.path import Path  # noqa: E402

import switchyard as sy  # noqa: E402
import switchyard.plot as syp  # noqa: E402
from conftest import THREE_MODES  # noqa: E402


def vertex_set(xy, digits=9):
    return {tuple(np.round(p, digits)) for p in np.asarray(xy)}


def rendered(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[:, :, :3].astype(int)


def pixel_at(fig, ax, x, y):
    img = rendered(fig)
    px, py = ax.transData.transform((x, y))
    return img[img.shape[0] - int(round(py)), int(round(px))]


def test_every_set_type_draws_its_exact_projection():
    fig, ax = plt.subplots()
    box = syp.plot_set(ax, sy.Box([0, 1, -5], [2, 3, 5]), dims=(0, 1))
    assert vertex_set(box.get_xy()) == {(0, 1), (2, 1), (2, 3), (0, 3)}
    z = sy.Zonotope([1, 0, 2], [[1, 0.5, 0, 0.2], [0, 1, 1, 0.1], [3, 3, 3, 3]])
    zp = syp.plot_set(ax, z, dims=(0, 1))
    assert vertex_set(zp.get_xy()) == vertex_set(sy.vertices(sy.project(z, [0, 1])))
    ball = syp.plot_set(ax, sy.Ball([1, 2, 3], 0.5), dims=(2, 0))
    assert tuple(ball.center) == (3, 1) and ball.radius == 0.5
    # A 3-D simplex as an H-polytope, projected by eliminating z: the triangle.
    A = np.vstack([-np.eye(3), np.ones((1, 3))])
    tri = syp.plot_set(ax, sy.HPolytope(A, [0, 0, 0, 1]), dims=(0, 1))
    assert vertex_set(tri.get_xy()) == {(0, 0), (1, 0), (0, 1)}
    # Onto (2, 0): the same triangle in (z, x).
    tri2 = syp.plot_set(ax, sy.HPolytope(A, [0, 0, 0, 1]), dims=(2, 0))
    assert vertex_set(tri2.get_xy()) == {(0, 0), (1, 0), (0, 1)}
    # A product over two blocks: the product of the 1-D projections.
    prod = sy.ProductSet(3).add([0], sy.Ball([1.0], 2.0)).add([1, 2], sy.Zonotope([0, 0], [[1, 1], [0, 1]]))
    pp = syp.plot_set(ax, prod, dims=(0, 1))
    assert vertex_set(pp.get_xy()) == {(-1, -2), (3, -2), (3, 2), (-1, 2)}
    # Both coordinates in one block: the block's projection.
    pz = syp.plot_set(ax, prod, dims=(1, 2))
    assert vertex_set(pz.get_xy()) == vertex_set(sy.vertices(sy.Zonotope([0, 0], [[1, 1], [0, 1]])))
    assert not any(p.switchyard_clipped for p in (box, zp, ball, tri, pp, pz))
    plt.close(fig)


def test_unbounded_sets_are_clipped_to_the_view_and_marked():
    fig, ax = plt.subplots()
    view = ((-4.0, 4.0), (-3.0, 3.0))
    band = sy.ProductSet(2).add([1], sy.Box([-1.0], [2.0], sy.Boundary.Open))  # p free
    patch = syp.plot_set(ax, band, view=view, color="C2")
    assert patch.switchyard_clipped
    assert vertex_set(patch.get_xy()) == {(-4, -1), (4, -1), (4, 2), (-4, 2)}
    marks = [l for l in ax.lines if l.get_gid() == "switchyard-unbounded"]
    assert sorted(m.get_marker() for m in marks) == ["<", ">"]  # the two cut sides, outward
    assert {tuple(np.round(m.get_xydata()[0], 9)) for m in marks} == {(-4, 0.5), (4, 0.5)}
    assert patch.get_linestyle() == "--"  # an open set
    assert ax.get_xlim() == view[0] and ax.get_ylim() == view[1]
    # A half-plane (an H-polytope unbounded in two directions).
    hp = syp.plot_set(ax, sy.HPolytope([[1.0, 1.0]], [0.0]), view=view)
    assert hp.switchyard_clipped
    xy = np.asarray(hp.get_xy())
    assert np.all(xy.sum(axis=1) <= 1e-9) and vertex_set(xy) >= {(-4, -3), (3, -3), (-3, 3), (-4, 3)}
    # Without a view: the finite bounds widened, the free coordinate ±10.
    fig2, ax2 = plt.subplots()
    p2 = syp.plot_set(ax2, band)
    assert p2.switchyard_clipped and ax2.get_xlim() == (-20.0, 20.0)
    plt.close(fig)
    plt.close(fig2)


def test_the_rendered_image_shows_the_set(out_dir):
    fig, ax = plt.subplots(figsize=(4, 3), dpi=100)
    syp.plot_set(ax, sy.Zonotope([0, 0], [[1, 0.5], [0, 1]]), color="#0000ff", alpha=1.0)
    ax.set_xlim(-3, 3)
    ax.set_ylim(-3, 3)
    inside, outside = pixel_at(fig, ax, 0, 0), pixel_at(fig, ax, 2.5, -2.5)
    assert tuple(inside) == (0, 0, 255) and tuple(outside) == (255, 255, 255)
    img = rendered(fig)
    blue = np.all(img == [0, 0, 255], axis=2).mean()
    # The parallelogram's area is 4 of the 36 of the view; the axes cover ~60 % of the figure.
    assert 0.03 < blue < 0.12
    for ext in ("png", "svg", "pdf"):
        path = pathlib.Path(out_dir) / f"plot_set.{ext}"
        fig.savefig(path)
        data = path.read_bytes()
        assert len(data) > 1000
    assert b"<path" in (pathlib.Path(out_dir) / "plot_set.svg").read_bytes()
    plt.close(fig)


def rk4(A, x0, t_end, dt=1e-3):
    """x' = A x from x0, the state at every multiple of dt (an integrator independent of reach)."""
    xs, x = [x0], np.array(x0, float)
    f = lambda y: A @ y  # noqa: E731
    for _ in range(int(round(t_end / dt))):
        k1 = f(x)
        k2 = f(x + dt / 2 * k1)
        k3 = f(x + dt / 2 * k2)
        k4 = f(x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        xs.append(x)
    return np.array(xs)


def test_the_drawn_tube_contains_simulated_trajectories():
    lib = sy.load_library(THREE_MODES)
    fig, ax = plt.subplots()
    r = np.array([1.5])
    coll = syp.plot_tube(ax, lib, "hold", r)
    tube = sy.mode_tube(lib, "hold")
    assert len(coll.get_paths()) == len(tube.times) - 1 == len(coll.switchyard_segments)
    paths = coll.get_paths()
    A = lib.mode("hold").A
    rng = np.random.default_rng(3)
    t = np.asarray(tube.times)
    step = int(round(lib.step / 1e-3))
    for _ in range(5):  # from points of S_hold(r) = ball of radius 4 around (r, 0), w = 0
        a, rho = rng.uniform(0, 2 * np.pi), 4 * np.sqrt(rng.uniform(0, 0.98))
        e = rk4(A, [rho * np.cos(a), rho * np.sin(a)], min(t[-1], 10.0))
        for k in range(0, min(len(t) - 1, len(e) // step), 7):
            x = e[k * step] + [r[0], 0.0]
            assert paths[k].contains_point(x, radius=1e-9) or paths[k].contains_point(x, radius=-1e-9), (k, x)
    # Over time: a band per segment containing v(t).
    fig2, ax2 = plt.subplots()
    band = syp.plot_tube(ax2, lib, "cruise", [2.0], dims=("t", 1), t0=1.0, label="tube")
    first = band.get_paths()[0].vertices
    assert first[:, 0].min() == pytest.approx(1.0)  # shifted by t0
    assert first[:, 1].min() <= -3.5 + 1e-9 and first[:, 1].max() >= 3.5 - 1e-9  # S_cruise = (-3.5, 3.5) at t0
    assert [t.get_text() for t in ax2.legend().get_texts()] == ["tube"]
    with pytest.raises(ValueError, match="coordinate p is free in mode cruise"):
        syp.plot_tube(ax2, lib, "cruise", [2.0], dims=(0, 1))
    plt.close(fig)
    plt.close(fig2)


def test_sweep_cells_and_plan_artists(out_dir):
    lib = sy.load_library(THREE_MODES)
    s = sy.sweep(lib, "cruise", "fast", grid=6)
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(12, 4))
    coll = syp.plot_sweep(a1, s)
    assert len(coll.get_paths()) == 36
    colors = coll.get_facecolors()
    expected = [matplotlib.colors.to_rgba(syp.VERDICT_COLORS[v]) for v in s.verdicts]
    # Cells are in the sweep's point order (one point per cell when both references are 1-D).
    assert np.allclose(colors, expected)
    for (x, y), v in coll.switchyard_cells.items():
        k = np.flatnonzero((s.from_refs[:, 0] == x) & (s.to_refs[:, 0] == y))[0]
        assert s.verdicts[k] == v
    g = sy.build_graph(lib)
    p = sy.plan(g, "hold", "fast", start_ref=[0.0])
    run = sy.simulate(g, p, x0=[1.0, -2.0])
    drawn = syp.plot_plan(a2, lib, p, run)
    assert len(drawn["sets"]) == 3
    stages = np.asarray(run.stage_of_sample)
    drawn_stages = [k for k in range(len(run.modes)) if np.sum(stages == k) >= 2]
    assert len(drawn["lines"]) == len(drawn_stages) >= 2
    for line, s_idx in zip(drawn["lines"], drawn_stages):
        xy = line.get_xydata()
        sel = np.flatnonzero(stages == s_idx)
        np.testing.assert_array_equal(xy[-len(sel):], run.states[sel][:, [0, 1]])
    np.testing.assert_array_equal(drawn["switches"].get_xydata(), run.switch_states[:, [0, 1]])
    over_time = syp.plot_plan(a3, lib, p, run, dims=("t", 1))
    assert over_time["sets"] == [] and np.array_equal(over_time["switches"].get_xdata(), run.switch_times)
    path = pathlib.Path(out_dir) / "plot_sweep_plan.png"
    fig.savefig(path)
    img = plt.imread(path)[:, :, :3]
    assert (img < 0.9).any(axis=2).mean() > 0.05  # not blank
    with pytest.raises(ValueError, match="not found"):
        syp.plot_plan(a2, lib, sy.plan(g, "fast", "hold"))
    plt.close(fig)
