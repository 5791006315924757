"""switchyard.plot: matplotlib drawings of switchyard's sets and results (docs/python.md).

Every function draws into a matplotlib Axes that you pass and returns what it drew, so that
you keep control of the figure (titles, limits, legends, saving).

- plot_set(ax, s, dims=(0, 1), view=None, **style): the exact projection of a Box, Zonotope,
  Ball, HPolytope or ProductSet onto two state coordinates. A set unbounded in the view is
  clipped to the view and its cut edges are marked with small outward triangles.
- plot_tube(ax, lib, mode, r, dims=(0, 1), times=None, **style): the sound reach tube of a mode
  for reference r, in the state plane or, with dims=("t", k), coordinate k over time.
- plot_sweep(ax, result, dims=(0, 1)): the verdicts of sweep() over two reference coordinates.
- plot_plan(ax, lib, plan, run=None, dims=(0, 1)): the initial sets S_i(r_i) of a plan's modes,
  with a simulated run (simulate()) on top and its switches marked.
"""

import math

import numpy as np
from matplotlib import colors as mcolors
from matplotlib import patches as mpatches
from matplotlib.collections import PatchCollection

from . import _switchyard as _sy

#: Colours of the sweep verdicts (consistent, not consistent, unknown, mixed within a cell).
VERDICT_COLORS = {
    "consistent": "#4daf4a",
    "not-consistent": "#e41a1c",
    "unknown": "#bdbdbd",
    "mixed": "#ff9f1c",
}

_TOL = 1e-9


# --- projections ---------------------------------------------------------------------------

class _Projection:
    """The projection of a set onto two coordinates: a polygon given by its vertices (bounded),
    a disk, or an intersection of half-planes A y <= b (possibly unbounded)."""

    def __init__(self, kind, vertices=None, center=None, radius=None, A=None, b=None, open_=False):
        self.kind, self.vertices, self.center, self.radius = kind, vertices, center, radius
        self.A, self.b, self.open = A, b, open_


def _halfplanes_of_box(lower, upper, open_=False):
    rows, rhs = [], []
    for k in range(2):
        if math.isfinite(upper[k]):
            rows.append([1.0 if k == 0 else 0.0, 1.0 if k == 1 else 0.0])
            rhs.append(upper[k])
        if math.isfinite(lower[k]):
            rows.append([-1.0 if k == 0 else 0.0, -1.0 if k == 1 else 0.0])
            rhs.append(-lower[k])
    return _Projection("halfplanes", A=np.array(rows).reshape(-1, 2), b=np.array(rhs), open_=open_)


def _fourier_motzkin(A, b, keep):
    """Projects {x : A x <= b} onto the coordinates `keep` (in that order) by eliminating the
    others one at a time (exact in exact arithmetic; rows are deduplicated)."""
    A, b = np.asarray(A, float), np.asarray(b, float)
    n = A.shape[1]
    for j in [c for c in range(n) if c not in keep]:
        pos, neg, zero = A[:, j] > 0, A[:, j] < 0, A[:, j] == 0
        rows, rhs = [A[zero]], [b[zero]]
        for p in np.flatnonzero(pos):
            for q in np.flatnonzero(neg):
                rows.append((A[p] * -A[q, j] + A[q] * A[p, j])[None, :])
                rhs.append(np.array([b[p] * -A[q, j] + b[q] * A[p, j]]))
        A, b = np.vstack(rows), np.concatenate(rhs)
        scale = np.max(np.abs(A), axis=1)
        nz = scale > 0
        if np.any(~nz & (b < -_TOL)):
            raise ValueError("plot_set: the H-polytope is empty")
        A, b = A[nz] / scale[nz, None], b[nz] / scale[nz]
        A, idx = np.unique(np.round(np.column_stack([A, b]), 12), axis=0, return_index=True)
        A, b = A[:, :-1], A[:, -1]
    return A[:, list(keep)], b


def _interval(s, k):
    """The projection of a set onto its coordinate k: (lower, upper)."""
    if isinstance(s, _sy.Box):
        return s.lower[k], s.upper[k]
    if isinstance(s, _sy.Ball):
        return s.center[k] - s.radius, s.center[k] + s.radius
    if isinstance(s, _sy.Zonotope):
        h = _sy.interval_hull(s)
        return h.lower[k], h.upper[k]
    if isinstance(s, _sy.HPolytope):
        A, b = _fourier_motzkin(s.A, s.b, [k])
        up = [b[i] / A[i, 0] for i in range(len(b)) if A[i, 0] > 0]
        lo = [b[i] / A[i, 0] for i in range(len(b)) if A[i, 0] < 0]
        return (max(lo) if lo else -math.inf), (min(up) if up else math.inf)
    raise TypeError(f"plot_set: not a set: {type(s).__name__}")


def _project(s, dims):
    i, j = dims
    if isinstance(s, _sy.ProductSet):
        where = {}
        for coords, block in s.blocks:
            for local, c in enumerate(coords):
                where[c] = (block, local)
        if i in where and j in where and where[i][0] is where[j][0]:
            return _project(where[i][0], (where[i][1], where[j][1]))
        lo, up = [-math.inf, -math.inf], [math.inf, math.inf]
        open_ = False
        for axis, c in enumerate(dims):
            if c in where:
                block, local = where[c]
                lo[axis], up[axis] = _interval(block, local)
                open_ = open_ or getattr(block, "boundary", None) == _sy.Boundary.Open
        return _halfplanes_of_box(lo, up, open_)
    if isinstance(s, _sy.Box):
        lo, up = s.lower[[i, j]], s.upper[[i, j]]
        return _halfplanes_of_box(lo, up, s.boundary == _sy.Boundary.Open)
    if isinstance(s, _sy.Zonotope):
        return _Projection("polygon", vertices=_sy.vertices(_sy.project(s, [i, j])))
    if isinstance(s, _sy.Ball):
        return _Projection("disk", center=np.asarray(s.center)[[i, j]], radius=s.radius,
                           open_=s.boundary == _sy.Boundary.Open)
    if isinstance(s, _sy.HPolytope):
        A, b = _fourier_motzkin(s.A, s.b, [i, j])
        return _Projection("halfplanes", A=A, b=b, open_=s.boundary == _sy.Boundary.Open)
    raise TypeError(f"plot_set: not a set: {type(s).__name__}")


def _clip(A, b, view):
    """The polygon {y : A y <= b} ∩ view (Sutherland-Hodgman on the view rectangle)."""
    (x0, x1), (y0, y1) = view
    poly = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    for a, c in zip(A, b):
        out = []
        for k in range(len(poly)):
            p, q = np.array(poly[k]), np.array(poly[(k + 1) % len(poly)])
            fp, fq = a @ p - c, a @ q - c
            if fp <= _TOL:
                out.append(tuple(p))
            if (fp < -_TOL and fq > _TOL) or (fp > _TOL and fq < -_TOL):
                t = fp / (fp - fq)
                out.append(tuple(p + t * (q - p)))
        poly = out
        if not poly:
            break
    return np.array(poly).reshape(-1, 2)


def _is_bounded(A):
    """Whether {y : A y <= b} (non-empty) is bounded: its recession cone {d : A d <= 0} is {0}.
    In the plane a non-trivial cone has an extreme ray on one of the lines a_i . d = 0."""
    if len(A) == 0 or np.linalg.matrix_rank(A) < 2:
        return False
    for a in A:
        for d in (np.array([-a[1], a[0]]), np.array([a[1], -a[0]])):
            if np.all(A @ d <= 1e-12 * np.linalg.norm(a)):
                return False
    return True


def _vertices_of_halfplanes(A, b):
    """The vertices of the bounded polygon {y : A y <= b}, counter-clockwise: the feasible
    intersections of pairs of boundary lines."""
    pts = []
    scale = 1.0 + np.max(np.abs(b))
    for i in range(len(A)):
        for j in range(i + 1, len(A)):
            M = np.array([A[i], A[j]])
            if abs(np.linalg.det(M)) < 1e-14:
                continue
            y = np.linalg.solve(M, [b[i], b[j]])
            if np.all(A @ y <= b + 1e-9 * scale):
                pts.append(y)
    if not pts:
        return np.zeros((0, 2))
    pts = np.unique(np.round(np.array(pts), 12), axis=0)
    c = pts.mean(axis=0)
    return pts[np.argsort(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))]


def _clipped_edges(vertices, view):
    """Midpoints and outward directions of the polygon edges that lie on the view's border."""
    (x0, x1), (y0, y1) = view
    tol = 1e-9 * max(x1 - x0, y1 - y0)
    marks = []
    for k in range(len(vertices)):
        p, q = vertices[k], vertices[(k + 1) % len(vertices)]
        for axis, value, direction in ((0, x0, "<"), (0, x1, ">"), (1, y0, "v"), (1, y1, "^")):
            if abs(p[axis] - value) <= tol and abs(q[axis] - value) <= tol and np.linalg.norm(q - p) > tol:
                marks.append(((p + q) / 2, direction))
    return marks


def _default_view(ax, proj):
    """The view for an unbounded set: the axes' limits when they hold data, else the set's
    finite bounds widened (or ±10 where the set gives none)."""
    if ax.has_data():
        return tuple(ax.get_xlim()), tuple(ax.get_ylim())
    finite = {0: [], 1: []}
    for a, c in zip(proj.A, proj.b):
        for axis in range(2):
            if abs(a[axis]) > 0 and abs(a[1 - axis]) == 0:
                finite[axis].append(c / a[axis])
    view = []
    for axis in range(2):
        v = finite[axis]
        lo, hi = (min(v), max(v)) if v else (-10.0, 10.0)
        if lo == hi:
            lo, hi = lo - 10.0, hi + 10.0
        pad = 0.5 * (hi - lo)
        view.append((lo - pad, hi + pad))
    return tuple(view)


def _style(ax, style, open_):
    """Patch properties: a translucent fill (alpha applies to the fill only) and an opaque
    outline of the same colour, dashed for an open set (its boundary is not part of it)."""
    color = style.pop("color", None) or ax._get_lines.get_next_color()
    alpha = style.pop("alpha", 0.3)
    s = {"facecolor": mcolors.to_rgba(style.pop("facecolor", color), alpha), "edgecolor": color, "linewidth": 1.2}
    if open_:
        s["linestyle"] = "--"
    s.update(style)
    return s


def plot_set(ax, s, dims=(0, 1), view=None, **style):
    """Draws the projection of s onto the coordinates dims (exact: zonotopes by their vertices,
    balls as disks, boxes and H-polytopes by their half-planes, product sets block by block).

    A set that is unbounded in the view is clipped to `view` ((xmin, xmax), (ymin, ymax);
    default: the axes' limits when they hold data, else the set's finite bounds widened) and
    the cut edges are marked by outward triangles; the view then becomes the axes' limits.
    Open sets get a dashed outline. style: matplotlib patch properties (color, facecolor,
    edgecolor, alpha, label, ...). Returns the patch (its .switchyard_clipped says whether
    the set was cut)."""
    proj = _project(s, tuple(dims))
    st = _style(ax, dict(style), proj.open)
    if proj.kind == "disk":
        patch = mpatches.Circle(proj.center, proj.radius, **st)
        patch.switchyard_clipped = False
        ax.add_patch(patch)
        ax.update_datalim([proj.center - proj.radius, proj.center + proj.radius])
        ax.autoscale_view()
        return patch
    if proj.kind == "polygon":
        v = proj.vertices
        if len(v) == 1:
            st.pop("facecolor", None)
            (line,) = ax.plot(v[:, 0], v[:, 1], "o", color=st.get("edgecolor"), label=st.get("label"))
            line.switchyard_clipped = False
            return line
        patch = mpatches.Polygon(v, closed=True, **st)
        patch.switchyard_clipped = False
        ax.add_patch(patch)
        ax.update_datalim(v)
        ax.autoscale_view()
        return patch
    # Half-planes: bounded ones need no view; unbounded ones are cut at it.
    if _is_bounded(proj.A):
        v = _vertices_of_halfplanes(proj.A, proj.b)
        marks = []
    else:
        if view is None:
            view = _default_view(ax, proj)
        v = _clip(proj.A, proj.b, view)
        marks = _clipped_edges(v, view)
    if len(v) == 0:
        raise ValueError("plot_set: the set is empty or does not meet the view")
    patch = mpatches.Polygon(v, closed=True, **st)
    patch.switchyard_clipped = bool(marks)
    ax.add_patch(patch)
    for mid, direction in marks:
        ax.plot([mid[0]], [mid[1]], direction, color=st["edgecolor"], markersize=7, clip_on=False,
                gid="switchyard-unbounded", label="_unbounded")
    if marks:
        ax.set_xlim(view[0])
        ax.set_ylim(view[1])
    else:
        ax.update_datalim(v)
        ax.autoscale_view()
    return patch


# --- tubes -----------------------------------------------------------------------------------

def initial_set(mode, r):
    """S_i(r) = initial ⊕ {initial_shift r} of a mode, as a ProductSet."""
    shift = np.asarray(mode.initial_shift) @ np.asarray(r, float)
    out = _sy.ProductSet(mode.state_dim)
    for coords, block in mode.initial.blocks:
        out.add(coords, _sy.translate(block, shift[coords]))
    return out


def _tracked_positions(tube, mode_name, lib, coords):
    pos = []
    for c in coords:
        if c not in tube.tracked:
            name = lib.states[c] if 0 <= c < len(lib.states) else c
            raise ValueError(f"plot_tube: coordinate {name} is free in mode {mode_name}: the tube does not bound it")
        pos.append(tube.tracked.index(c))
    return pos


def plot_tube(ax, lib, mode, r, dims=(0, 1), times=None, tube=None, t0=0.0, **style):
    """Draws the sound reach tube of `mode` for the constant reference r: every state reached
    from S_mode(r) lies in the drawn region (Section 3 of the paper; docs/reach.md).

    dims=(i, j): the state plane; the segment enclosures over [t_k, t_k+1] are drawn for the
    segments that contain `times` (default: every segment, so the union of the drawn sets
    covers the whole tube). dims=("t", k): coordinate k against time, as one band per
    segment, shifted by t0 (the time the mode starts, e.g. a run's switch time). tube: a
    ModeTube to reuse (default: mode_tube(lib, mode)). The fill is opaque unless alpha is
    given, so the union of the overlapping segments shows as one region. Returns the
    PatchCollection (a label goes to an empty proxy patch, since legends skip collections)."""
    r = np.atleast_1d(np.asarray(r, float))
    tube = tube or _sy.mode_tube(lib, mode)
    color = style.pop("color", None) or ax._get_lines.get_next_color()
    label = style.pop("label", None)
    t = np.asarray(tube.times)
    if times is None:
        segments = range(len(t) - 1)
    else:
        segments = sorted({int(np.clip(np.searchsorted(t, x, side="right") - 1, 0, len(t) - 2)) for x in np.atleast_1d(times)})
    patches = []
    if dims[0] == "t":
        (k,) = _tracked_positions(tube, mode, lib, [dims[1]])
        lo_all, hi_all = [], []
        for s in segments:
            lo, hi = _interval(tube.segment_set(s, r), k)
            patches.append(mpatches.Rectangle((t0 + t[s], lo), t[s + 1] - t[s], hi - lo))
            lo_all.append(lo)
            hi_all.append(hi)
        limits = [[t0 + t[segments[0]], min(lo_all)], [t0 + t[segments[-1] + 1], max(hi_all)]]
    else:
        pos = _tracked_positions(tube, mode, lib, list(dims))
        pts = []
        for s in segments:
            v = _sy.vertices(_sy.project(tube.segment_set(s, r), pos))
            patches.append(mpatches.Polygon(v, closed=True))
            pts.append(v)
        pts = np.vstack(pts)
        limits = [pts.min(axis=0), pts.max(axis=0)]
    st = {"facecolor": color, "edgecolor": "none", "linewidth": 0}
    st.update(style)
    coll = PatchCollection(patches, **st)
    ax.add_collection(coll)
    if label:
        ax.fill([], [], facecolor=st["facecolor"], edgecolor=st["edgecolor"], alpha=st.get("alpha"), label=label)
    ax.update_datalim(limits)
    ax.autoscale_view()
    coll.switchyard_segments = list(segments)
    return coll


# --- sweeps and plans --------------------------------------------------------------------------

def plot_sweep(ax, result, dims=(0, 1), legend=True):
    """Draws the verdicts of a sweep (sweep()) over two of its reference coordinates: dims
    index the concatenated reference (r_from, r_to), default the first of each when both are
    1-D. Each grid point is a cell coloured by its verdict (VERDICT_COLORS); over more than two
    reference coordinates a cell shows the verdict common to the points it stands for, or
    "mixed". Returns the PatchCollection (its .switchyard_cells maps cell -> verdict)."""
    refs = np.hstack([result.from_refs, result.to_refs])
    verdicts = np.asarray(result.verdicts)
    i, j = dims
    xs, ys = np.unique(refs[:, i]), np.unique(refs[:, j])
    cells = {}
    for p, v in zip(refs[:, [i, j]], verdicts):
        key = (p[0], p[1])
        cells[key] = v if cells.get(key, v) == v else "mixed"

    def half_steps(a):
        if len(a) == 1:
            return np.array([0.5])
        d = np.diff(a)
        return np.concatenate([[d[0]], np.minimum(d[:-1], d[1:]) if len(d) > 1 else [], [d[-1]]]) / 2

    hx, hy = dict(zip(xs, half_steps(xs))), dict(zip(ys, half_steps(ys)))
    patches, colors = [], []
    for (x, y), v in cells.items():
        patches.append(mpatches.Rectangle((x - hx[x], y - hy[y]), 2 * hx[x], 2 * hy[y]))
        colors.append(VERDICT_COLORS[v])
    coll = PatchCollection(patches, facecolor=colors, edgecolor="face", linewidth=0.3)
    ax.add_collection(coll)
    ax.update_datalim([[xs[0] - hx[xs[0]], ys[0] - hy[ys[0]]], [xs[-1] + hx[xs[-1]], ys[-1] + hy[ys[-1]]]])
    ax.autoscale_view()
    nf = result.from_refs.shape[1]
    names = [f"r_{result.from_mode}[{k}]" for k in range(nf)] + [f"r_{result.to_mode}[{k}]" for k in range(result.to_refs.shape[1])]
    ax.set_xlabel(names[i])
    ax.set_ylabel(names[j])
    if legend:
        present = [v for v in VERDICT_COLORS if v in cells.values()]
        # Below the axes: inside, a legend would cover cells.
        ax.legend(handles=[mpatches.Patch(color=VERDICT_COLORS[v], label=v) for v in present], loc="upper center",
                  bbox_to_anchor=(0.5, -0.12), ncol=len(present), fontsize="small", frameon=False)
    coll.switchyard_cells = cells
    return coll


def plot_plan(ax, lib, plan, run=None, dims=(0, 1), sets=True):
    """Draws a plan (plan()): in the state plane dims=(i, j), the initial set S_q(r_q) of every
    mode of the sequence (labelled with its name), and a run (simulate()) on top, coloured by
    mode, its switches marked. dims=("t", k): state k of the run against time, the switch times
    as vertical lines. Returns a dict {"sets": [...], "lines": [...], "switches": artist}."""
    if not plan.get("found"):
        raise ValueError(f"plot_plan: the plan was not found: {plan.get('reason', '')}")
    out = {"sets": [], "lines": [], "switches": None}
    colors = {}
    for step in plan["references"]:
        name = step["mode"]
        if name not in colors:
            colors[name] = ax._get_lines.get_next_color()
    if dims[0] != "t" and sets:
        for step in plan["references"]:
            mode = lib.mode(step["mode"])
            patch = plot_set(ax, initial_set(mode, step["r"]), dims, color=colors[step["mode"]], alpha=0.2,
                             label=f"S_{step['mode']}(r)")
            out["sets"].append(patch)
    if run is not None:
        stages = np.asarray(run.stage_of_sample)
        for s, name in enumerate(run.modes):
            sel = np.flatnonzero(stages == s)
            if len(sel) < 2:  # a stage that switched at once (x0 already in the next set) draws no line
                continue
            if s > 0:  # join the stages at the switch
                sel = np.concatenate([[sel[0] - 1], sel])
            if dims[0] == "t":
                x, y = run.times[sel], run.states[sel, dims[1]]
            else:
                x, y = run.states[sel, dims[0]], run.states[sel, dims[1]]
            (line,) = ax.plot(x, y, color=colors[name], linewidth=1.6, label=f"run in {name}")
            out["lines"].append(line)
        if len(run.switch_times):
            if dims[0] == "t":
                for ts in run.switch_times:
                    ax.axvline(ts, color="0.4", linestyle=":", linewidth=1)
                out["switches"] = ax.plot(run.switch_times, run.switch_states[:, dims[1]], "kx", label="switch")[0]
            else:
                out["switches"] = ax.plot(run.switch_states[:, dims[0]], run.switch_states[:, dims[1]], "kx", markersize=8,
                                          label="switch")[0]
        ax.plot(*(([run.times[0]], [run.states[0, dims[1]]]) if dims[0] == "t" else ([run.x0[dims[0]]], [run.x0[dims[1]]])),
                "ko", markersize=4, label="x0")
    names = lib.states
    ax.set_xlabel("t [s]" if dims[0] == "t" else names[dims[0]])
    ax.set_ylabel(names[dims[1]])
    return out
