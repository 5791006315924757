"""explain from Python against `switchyard explain` on the same inputs: the dict equals the
command line's JSON, the words equal its output, over R^ij and at one reference pair, and its
errors are the command line's."""

import json

import pytest

import switchyard as sy
from conftest import SOURCE_DIR, THREE_MODES

HOLD_TIGHT = SOURCE_DIR / "tests" / "apps" / "hold-tight.toml"

CASES = [
    (THREE_MODES, "hold", "cruise", None, None, {}),
    (THREE_MODES, "hold", "fast", None, None, {}),
    (THREE_MODES, "hold", "hold", None, None, {}),
    (THREE_MODES, "cruise", "fast", [2.5], [3.0], {}),
    (THREE_MODES, "fast", "cruise", [3.0], [-3.0], {}),
    (HOLD_TIGHT, "hold", "cruise", None, None, {}),
    (HOLD_TIGHT, "hold", "cruise", None, None, {"step": 0.02}),
]


def cli_args(path, a, b, ra, rb, overrides):
    args = ["explain", path, "--from", a, "--to", b]
    if ra is not None:
        args += [f"--from-ref={','.join(map(repr, ra))}", f"--to-ref={','.join(map(repr, rb))}"]
    for k, v in overrides.items():
        args += [f"--{k.replace('_', '-')}", v]
    return args


@pytest.mark.parametrize("path,a,b,ra,rb,overrides", CASES)
def test_explain_equals_the_command_line(cli, out_dir, path, a, b, ra, rb, overrides):
    lib = sy.load_library(path)
    got = sy.explain(lib, a, b, ra, rb, **overrides)
    out = out_dir / "explain.json"
    p = cli(*cli_args(path, a, b, ra, rb, overrides), "--json", out)
    assert got == json.loads(out.read_text())
    assert sy.explain(lib, a, b, ra, rb, text=True, **overrides) == p.stdout
    assert got["from"] == a and got["to"] == b and "explanation" in got


def test_explain_names_the_deciding_inequality():
    # The hold case of docs/graph.md: hold -> cruise is unknown at step 0.05, the limit is
    # X_hold's v <= 4.05 on the first segment, and a finer step decides it.
    lib = sy.load_library(HOLD_TIGHT)
    e = sy.explain(lib, "hold", "cruise")
    assert e["verdict"] == "unknown"
    assert e["explanation"]["hint"] == "finer-step"
    assert e["explanation"]["margin"] < 0
    finer = sy.explain(lib, "hold", "cruise", step=0.02)
    assert finer["verdict"] == "consistent" and finer["explanation"]["margin"] > 0


def test_explain_errors(cli):
    lib = sy.load_library(THREE_MODES)
    with pytest.raises(ValueError, match="nope"):
        sy.explain(lib, "nope", "hold")
    with pytest.raises(ValueError, match="both"):
        sy.explain(lib, "hold", "cruise", [0.0], None)
    with pytest.raises(ValueError, match="reference components"):
        sy.explain(lib, "hold", "cruise", [0.0, 1.0], [0.0])
    with pytest.raises(ValueError):
        sy.explain(lib, "cruise", "fast", [9.0], [3.0])  # outside R_cruise
    with pytest.raises(ValueError, match="step"):
        sy.explain(lib, "hold", "cruise", step=-1.0)
