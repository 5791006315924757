"""The result store from Python: build_graph(store=...) gives the graph of a build without it,
byte for byte; a second build reads everything and computes nothing; a changed mode costs only
its pairs; store_info and store_gc report as `switchyard store info|gc` does; an unusable file
is a StoreError, never a result."""

import pytest

import switchyard as sy
from conftest import THREE_MODES


def test_store_build_equals_a_build_without_it(out_dir, cli):
    path = out_dir / "python-store.sqlite"
    lib = sy.synthetic_library(12, 3)
    plain = sy.build_graph(lib).to_json()
    first = sy.build_graph(lib, store=path, rebuild_store=True)
    assert first.to_json() == plain
    n = len(lib)
    assert first.store_stats == {"tubes_computed": n, "tubes_read": 0, "pairs_computed": n * n, "pairs_read": 0}
    second = sy.build_graph(lib, store=path)
    assert second.to_json() == plain
    # Every pair is stored, so no tube is needed: none is read or computed.
    assert second.store_stats == {"tubes_computed": 0, "tubes_read": 0, "pairs_computed": 0, "pairs_read": n * n}
    assert sy.build_graph(lib).store_stats is None

    info = sy.store_info(path, verify=True)
    assert info["tubes"] == n and info["pairs"] == n * n and info["modes"] == n
    assert [r["label"] for r in info["roots"]] == ["python:" + lib.name]
    # The command line reads the same store.
    assert f"pairs: {n * n}" in cli("store", "info", path).stdout


def test_changing_one_mode_computes_only_its_pairs(out_dir):
    path = out_dir / "python-store-change.sqlite"
    three = sy.load_library(THREE_MODES)
    sy.build_graph(three, store=path, rebuild_store=True, store_root="three")
    # Another library with one mode fewer under another root: everything it needs is stored.
    two = sy.Library(three.states, [three.mode("hold"), three.mode("cruise")], step=three.step, horizon=three.horizon)
    g = sy.build_graph(two, store=path, store_root="two")
    assert g.store_stats["pairs_computed"] == 0 and g.store_stats["tubes_computed"] == 0
    assert g.to_json() == sy.build_graph(two).to_json()
    # A different step is other settings: all of three is computed again. Root "three" moves
    # to step 0.04; at 0.05 root "two" still reaches hold's and cruise's tubes and 4 pairs, so
    # fast's tube and its 5 pairs are unreachable, and gc deletes exactly those.
    g = sy.build_graph(three, store=path, store_root="three", step=0.04)
    assert g.store_stats["pairs_computed"] == 9 and g.store_stats["tubes_computed"] == 3
    info = sy.store_info(path)
    assert info["settings"] == 2
    assert info["unreachable"] == {"tubes": 1, "pairs": 5, "modes": 0, "settings": 0}
    removed = sy.store_gc(path)
    assert (removed["tubes"], removed["pairs"]) == (1, 5) and removed["bytes_after"] <= removed["bytes_before"]
    assert sy.store_info(path)["unreachable"] == {"tubes": 0, "pairs": 0, "modes": 0, "settings": 0}


def test_an_unusable_store_is_an_error(out_dir):
    bad = out_dir / "not-a-store.sqlite"
    bad.write_bytes(b"this is not a SQLite database, it is a text file" * 100)
    lib = sy.load_library(THREE_MODES)
    with pytest.raises(sy.StoreError, match="not-a-store"):
        sy.build_graph(lib, store=bad)
    with pytest.raises(sy.StoreError):
        sy.store_info(bad)
    assert issubclass(sy.StoreError, RuntimeError)
    # rebuild_store replaces it.
    assert sy.build_graph(lib, store=bad, rebuild_store=True).store_stats["pairs_computed"] == 9
