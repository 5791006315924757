"""switchyard: mode switching synthesis for reachability specifications
(Koo, Pappas, Sastry, HSCC 2001), from Python.

The names follow the C++ API (docs/python.md):

- sets: Box, Zonotope, Ball, HPolytope, ProductSet; minkowski_sum, linear_map, interval_hull,
  support, reduce_order, project, vertices; contains(outer, inner_or_point) -> ContainmentResult
  with .verdict (Verdict.Contained / NotContained / Unknown) and .holds().
- libraries: load_library(path) -> Library (.states, .modes, .mode(name), .save(path));
  SetpointMode(...) and Library(states, modes) build them from numpy arrays.
- analyses: build_graph(lib) -> Graph (.transitions, .rejected, .submodes, .links, .to_json);
  plan(graph, start, target, ...) -> dict; sweep(lib, from_mode, to_mode, grid=N) -> SweepResult;
  simulate(graph, plan) -> Run (unpacks as times, states); explain(lib, from_mode, to_mode, ...) -> dict;
  build_graph(lib, store=FILE) with store_info(FILE) / store_gc(FILE); assumption1(lib) -> {mode: dict};
  paper(out_dir) -> the helicopter example of Section 5 (results and figures).
- from plants: regulator_mode(A, B, K, ...) -> LinearRegulator (.mode); lqr(A, B, Q, R); place_poles(A, B, poles).
- switchyard.plot: matplotlib drawings of sets, tubes, sweeps and plans.

Errors are the C++ ones with the same messages: ValueError (LoadError for a library file, with
file:line:column), PlantError (a ValueError with .field), SizeLimitError, OutputError (an OSError),
StoreError and StoreFormatError (RuntimeErrors).
"""

from ._switchyard import (  # noqa: F401
    Ball,
    LinearRegulator,
    LqrResult,
    PlantError,
    StoreError,
    StoreFormatError,
    Boundary,
    Box,
    Cancelled,
    ContainmentResult,
    Graph,
    HPolytope,
    Library,
    LoadError,
    OutputError,
    ProductSet,
    Run,
    SetpointMode,
    SizeLimitError,
    SweepResult,
    Verdict,
    Zonotope,
    affine_map,
    assumption1,
    build_graph,
    contains,
    explain,
    halfspaces,
    interval_hull,
    linear_map,
    lqr,
    load_library,
    load_library_from_string,
    minkowski_sum,
    mode_tube,
    ModeTube,
    paper,
    place_poles,
    plan,
    project,
    reduce_order,
    regulator_mode,
    simulate,
    store_gc,
    store_info,
    support,
    support_point,
    sweep,
    synthetic_library,
    to_zonotope,
    translate,
    vertices,
)

Mode = SetpointMode

__all__ = [name for name in dir() if not name.startswith("_")]
