"""Shared fixtures of the pytest suites (run from ctest: python/CMakeLists.txt sets the
environment). They compare the bindings with the command line on the same inputs."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("SWITCHYARD_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
HELICOPTER = SOURCE_DIR / "apps" / "helicopter" / "helicopter.toml"
THREE_MODES = SOURCE_DIR / "examples" / "three-modes.toml"


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def cli():
    """Runs the switchyard command line: cli(args...) -> CompletedProcess (text)."""
    exe = os.environ.get("SWITCHYARD_CLI")
    if not exe:
        pytest.skip("SWITCHYARD_CLI not set (the command line was not built)")

    def run(*args, expect=0):
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
        assert p.returncode == expect, f"switchyard {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
        return p

    return run


@pytest.fixture(scope="session")
def out_dir(tmp_path_factory):
    """A folder for files the tests write (kept under the build folder when run from ctest)."""
    given = os.environ.get("SWITCHYARD_TEST_OUT")
    if given:
        d = pathlib.Path(given)
        d.mkdir(parents=True, exist_ok=True)
        return d
    return tmp_path_factory.mktemp("switchyard")


def read_json(path):
    with open(path) as f:
        return json.load(f)
