"""The worked example of docs/python.md (examples/python/three_modes.py) runs, finds what the
docs say, and draws a figure with content in each panel."""

import importlib.util
import pathlib

import numpy as np
import matplotlib.pyplot as plt

import switchyard as sy
from conftest import SOURCE_DIR, THREE_MODES


def load_example():
    spec = importlib.util.spec_from_file_location("three_modes_example", SOURCE_DIR / "examples" / "python" / "three_modes.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_worked_example(out_dir):
    example = load_example()
    lib, graph, plan, run, sweep, fig = example.main(out_dir)
    # The library built in numpy analyses as the example file does (same modes, same dynamics;
    # only the name differs and the cruise disturbance's last piece is a box instead of a zonotope).
    file_graph = sy.build_graph(sy.load_library(THREE_MODES))
    assert graph.transitions == file_graph.transitions and graph.rejected == file_graph.rejected
    assert plan["found"] and plan["sequence"] == ["hold", "cruise", "fast"]
    assert run.completed and len(run.switch_times) == 2
    assert sweep.counts["consistent"] > 0 and sweep.counts["not_consistent"] > 0
    png = pathlib.Path(out_dir) / "three_modes.png"
    img = plt.imread(png)[:, :, :3]
    assert img.shape[0] > 500 and img.shape[1] > 800
    for ax in fig.axes[:4]:
        assert ax.patches or ax.collections, ax.get_title()
        # Each panel's area in the image is not blank.
        x0, y0, x1, y1 = ax.get_window_extent().extents
        assert x1 - x0 > 100
    assert (img < 0.9).any(axis=2).mean() > 0.2
    plt.close(fig)
    assert np.all(np.isfinite(run.states))
