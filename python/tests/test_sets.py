"""The sets from Python against independent numpy computations: properties and numpy round
trips, the operations, containment against exact membership, vertices against a brute-force
convex hull, and the C++ errors."""

import itertools

import numpy as np
import pytest

import switchyard as sy

rng = np.random.default_rng(18)


def sign_points(z):
    """Every point c + G s for s in {-1, 1}^g (the zonotope is their convex hull)."""
    c, G = np.asarray(z.center), np.asarray(z.generators)
    return np.array([c + G @ np.array(s) for s in itertools.product([-1.0, 1.0], repeat=G.shape[1])])


def convex_hull_2d(points):
    """Andrew's monotone chain, counter-clockwise, collinear points dropped."""
    pts = sorted(map(tuple, np.round(points, 12)))
    pts = list(dict.fromkeys(pts))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-12:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-12:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def test_properties_and_numpy_views():
    c = np.array([1.0, -2.0, 0.5])
    G = rng.normal(size=(3, 5))
    z = sy.Zonotope(c, G)
    assert z.dim == 3 and z.num_generators == 5
    assert z.generators.shape == (3, 5)  # n x g: one column per generator
    np.testing.assert_array_equal(z.center, c)
    np.testing.assert_array_equal(z.generators, G)
    # Views of the set's own memory, read-only, alive as long as they are.
    g1, g2 = z.generators, z.generators
    assert np.shares_memory(g1, g2)
    assert not g1.flags.writeable
    with pytest.raises(ValueError):
        g1[0, 0] = 3.0
    del z
    np.testing.assert_array_equal(g1, G)
    # The input is copied into the set: changing it afterwards changes nothing.
    z = sy.Zonotope(c, G)
    G[0, 0] = 99.0
    assert z.generators[0, 0] != 99.0
    b = sy.Box([0, -1], [2, np.inf], sy.Boundary.Open)
    np.testing.assert_array_equal(b.lower, [0, -1])
    assert b.upper[1] == np.inf and b.boundary == sy.Boundary.Open and not b.is_bounded()
    ball = sy.Ball([1, 2], 0.5)
    assert ball.radius == 0.5 and ball.dim == 2
    p = sy.HPolytope([[1, 0], [0, 1]], [1, 2])
    assert p.A.shape == (2, 2) and p.num_constraints == 2
    np.testing.assert_array_equal(sy.Box([0, 0], [2, 4]).center, [1, 2])
    z0 = sy.Zonotope([1, 2])
    assert z0.num_generators == 0


def test_operations_against_numpy():
    a = sy.Zonotope(rng.normal(size=3), rng.normal(size=(3, 4)))
    b = sy.Zonotope(rng.normal(size=3), rng.normal(size=(3, 2)))
    s = sy.minkowski_sum(a, b)
    np.testing.assert_allclose(s.center, a.center + b.center)
    np.testing.assert_allclose(s.generators, np.hstack([a.generators, b.generators]))
    M = rng.normal(size=(2, 3))
    m = sy.linear_map(M, a)
    np.testing.assert_allclose(m.center, M @ a.center)
    np.testing.assert_allclose(m.generators, M @ a.generators)
    h = sy.interval_hull(a)
    r = np.abs(a.generators).sum(axis=1)
    np.testing.assert_allclose(h.lower, a.center - r)
    np.testing.assert_allclose(h.upper, a.center + r)
    for _ in range(20):
        d = rng.normal(size=3)
        assert sy.support(a, d) == pytest.approx(max(sign_points(a) @ d), rel=1e-12)
    box = sy.Box([-1, 0, 2], [1, 3, 2.5])
    d = np.array([1.0, -2.0, 0.5])
    assert sy.support(box, d) == pytest.approx(1 + 0 + 1.25)
    assert sy.support(sy.Ball([1, 1, 1], 2.0), d) == pytest.approx(d.sum() + 2 * np.linalg.norm(d))
    bs = sy.minkowski_sum(box, sy.Box([0, 0, 0], [1, 1, 1]))
    np.testing.assert_allclose(bs.upper, [2, 4, 3.5])
    p = sy.project(a, [2, 0])
    np.testing.assert_allclose(p.generators, a.generators[[2, 0], :])


def test_reduce_order_encloses():
    z = sy.Zonotope(rng.normal(size=2), rng.normal(size=(2, 12)))
    for method in ("girard", "combastel", "pca"):
        r = sy.reduce_order(z, 2, method=method)
        assert r.num_generators <= 4
        for x in sign_points(z)[::37]:
            assert sy.contains(r, x).verdict != sy.Verdict.NotContained
        assert sy.contains(r, z).verdict != sy.Verdict.NotContained
    with pytest.raises(ValueError, match="method must be"):
        sy.reduce_order(z, 2, method="nope")


def test_contains_against_exact_membership():
    box = sy.Box([-1, -2], [1, 2])
    for x in rng.uniform(-3, 3, size=(200, 2)):
        inside = bool(np.all(np.abs(x) <= [1, 2]))
        res = sy.contains(box, x)
        assert res.verdict == (sy.Verdict.Contained if inside else sy.Verdict.NotContained)
        assert res.holds() == inside
    # A 2-D zonotope: inside iff every facet inequality of its convex hull holds.
    z = sy.Zonotope([0.5, 0], [[1, 0.5, -0.3], [0, 1, 0.4]])
    hull = convex_hull_2d(sign_points(z))
    for x in rng.uniform(-3, 3, size=(300, 2)):
        e = np.roll(hull, -1, axis=0) - hull
        margins = e[:, 0] * (x[1] - hull[:, 1]) - e[:, 1] * (x[0] - hull[:, 0])
        if np.min(np.abs(margins)) < 1e-9:
            continue
        res = sy.contains(z, x)
        assert res.verdict != sy.Verdict.Unknown
        assert res.holds() == bool(np.all(margins > 0))
    inner = sy.Zonotope([0, 0], [[0.5, 0], [0, 0.5]])
    assert sy.contains(box, inner).holds()
    far = sy.contains(box, sy.Zonotope([5, 0], [[0.5], [0]]))
    assert far.verdict == sy.Verdict.NotContained
    assert far.witness is not None and not sy.contains(box, far.witness).holds()
    assert sy.contains(sy.Ball([0, 0], 1), [0.6, 0.6]).holds()
    assert not sy.contains(sy.Ball([0, 0], 1), [0.8, 0.8]).holds()
    assert sy.contains(sy.HPolytope([[1, 1]], [1]), [0.2, 0.3]).holds()
    prod = sy.ProductSet(3).add([0], sy.Box([-1], [1])).add([1, 2], sy.Ball([0, 0], 1))
    assert sy.contains(prod, [0.5, 0.1, 0.1]).holds()
    assert not sy.contains(prod, [2, 0, 0]).holds()
    assert [c for c, _ in prod.blocks] == [[0], [1, 2]]
    assert isinstance(prod.blocks[1][1], sy.Ball)


def test_vertices_against_brute_force_hull():
    for g in (1, 2, 3, 6):
        z = sy.Zonotope(rng.normal(size=2), rng.normal(size=(2, g)))
        v = sy.vertices(z)
        hull = convex_hull_2d(sign_points(z))
        assert v.shape == hull.shape
        # Same vertex set (the start may differ); counter-clockwise: positive signed area.
        assert {tuple(np.round(p, 9)) for p in v} == {tuple(np.round(p, 9)) for p in hull}
        area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
        assert area > 0 if g > 1 else area == pytest.approx(0)
    v = sy.vertices(sy.Box([0, 0], [2, 1]))
    assert {tuple(p) for p in v} == {(0, 0), (2, 0), (2, 1), (0, 1)}
    with pytest.raises(ValueError, match="expected a 2-D set"):
        sy.vertices(sy.Zonotope([0, 0, 0], np.eye(3)))


def test_cpp_errors_become_python_exceptions():
    with pytest.raises(ValueError) as e:
        sy.Box([0, 1], [1])
    assert "expected" in str(e.value) or "dimension" in str(e.value)
    with pytest.raises(ValueError):
        sy.Zonotope([0, 0], np.ones((3, 2)))
    with pytest.raises(ValueError):
        sy.Ball([0, 0], -1)
    with pytest.raises(ValueError):
        sy.ProductSet(2).add([0, 0], sy.Box([0, 0], [1, 1]))
    with pytest.raises(ValueError, match="ProductSet.add: expected a Box"):
        sy.ProductSet(2).add([0], "box")
    big = sy.Zonotope(np.zeros(12), rng.normal(size=(12, 60)))
    with pytest.raises(sy.SizeLimitError):
        sy.halfspaces(big)
    assert issubclass(sy.SizeLimitError, ValueError)
    assert {v.name for v in sy.Verdict.__members__.values()} == {"Contained", "NotContained", "Unknown"}
