"""`switchyard plot` (the command line, drawn by switchyard::render): each kind of picture is
written and has content (pixels of the set colours, one SVG path per tube segment), and bad
requests end with exit 2 and write nothing."""

import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import switchyard as sy  # noqa: E402
from conftest import HELICOPTER, THREE_MODES  # noqa: E402

CASES = {
    "sets": [],
    "tube": ["--mode", "hold", "--from-ref=1"],
    "sweep": ["--from", "cruise", "--to", "fast", "--grid", "9"],
    "run": ["--from", "hold", "--to", "fast", "--from-ref=0"],
}


def non_white(path):
    img = plt.imread(path)[:, :, :3]
    return (img < 0.95).any(axis=2).mean()


@pytest.mark.parametrize("what", list(CASES))
def test_each_picture_is_written_with_content(cli, out_dir, what):
    png = out_dir / f"cli-{what}.png"
    p = cli("plot", THREE_MODES, "--what", what, *CASES[what], "-o", png)
    assert f"wrote {png}" in p.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert non_white(png) > 0.15  # sets and cells fill a good part of the panel
    svg = out_dir / f"cli-{what}.svg"
    cli("plot", THREE_MODES, "--what", what, *CASES[what], "-o", svg)
    text = svg.read_text()
    paths = len(re.findall(r"<path", text))
    if what == "tube":
        # One filled path per segment of the tube (at least), as the Python tube has.
        segments = len(sy.mode_tube(sy.load_library(THREE_MODES), "hold").times) - 1
        assert paths >= segments
    if what == "sweep":
        assert paths >= 9 * 9  # one cell per grid point
    pdf = out_dir / f"cli-{what}.pdf"
    cli("plot", THREE_MODES, "--what", what, *CASES[what], "-o", pdf)
    assert pdf.read_bytes()[:5] == b"%PDF-"


def test_the_sets_picture_shows_each_set_colour(cli, out_dir):
    png = out_dir / "cli-sets-colours.png"
    cli("plot", THREE_MODES, "--what", "sets", "-o", png)
    img = (plt.imread(png)[:, :, :3] * 255).astype(int)
    colours = {tuple(c) for c in img.reshape(-1, 3)[::7]}
    # The translucent fills over white and over each other give many distinct colours.
    assert len(colours) > 20
    # A helicopter picture in other coordinates, by name.
    heli = out_dir / "cli-heli-sets.png"
    cli("plot", HELICOPTER, "--what", "sets", "--dims", "v_x,v_z", "-o", heli)
    assert non_white(heli) > 0.1
    assert not np.array_equal(plt.imread(heli), plt.imread(png))


@pytest.mark.parametrize("args, message", [
    (["--what", "tube", "--mode", "cruise"], "p is free in mode cruise"),
    (["--what", "tube", "--mode", "nope"], "--mode"),
    (["--what", "tube"], "--mode is required"),
    (["--what", "sets", "--dims", "p,p"], "two different coordinates"),
    (["--what", "sets", "--dims", "p,w"], "\"w\" is neither a state"),
    (["--what", "sweep", "--from", "cruise"], "--to is required"),
])
def test_bad_requests_exit_2_and_write_nothing(cli, out_dir, args, message):
    png = out_dir / "cli-refused.png"
    png.unlink(missing_ok=True)
    p = cli("plot", THREE_MODES, *args, "-o", png, expect=2)
    assert message in p.stderr
    assert not png.exists()


def test_refused_output_and_no_plan(cli, out_dir):
    p = cli("plot", THREE_MODES, "--what", "sets", "-o", out_dir / "plot.gif", expect=2)
    assert "-o:" in p.stderr
    nope = out_dir / "cli-noplan.png"
    nope.unlink(missing_ok=True)
    cli("plot", THREE_MODES, "--what", "run", "--from", "fast", "--to", "hold", "-o", nope, expect=4)
    assert not nope.exists()
