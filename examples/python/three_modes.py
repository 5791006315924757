"""The worked example of docs/python.md: a three-mode library built in numpy, analysed, and
drawn (its sets, a tube, a sweep and a plan with a simulated run).

    PYTHONPATH=build/python python3 examples/python/three_modes.py [OUT_DIR]

writes OUT_DIR/three_modes.png (default: the current folder) and prints what it found.
"""

import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import switchyard as sy  # noqa: E402
import switchyard.plot as syp  # noqa: E402


def three_mode_library():
    """A point mass on a line, x = [p, v]: hold a position, cruise at a velocity, fly fast."""
    states = ["p", "v"]
    open_ = sy.Boundary.Open
    hold = sy.SetpointMode(
        name="hold", states=states,
        references=sy.Box([-math.inf], [math.inf]),          # any position can be held
        equilibrium_map=np.array([[1.0], [0.0]]),            # x*(r) = (r, 0)
        tracked=["p", "v"],
        A=np.array([[0.0, 1.0], [-1.0, -2.0]]),              # e' = A e + B w, poles at -1
        B=np.array([[0.0], [1.0]]),
        disturbance=sy.Box([-0.05], [0.05]),                  # |w| <= 0.05
        initial=sy.ProductSet(2).add([0, 1], sy.Ball([0.0, 0.0], 4.0, open_)),
        initial_shift="equilibrium",                          # S_hold(r): the ball moves with r
        constraints=sy.ProductSet(2).add([1], sy.Box([-6.0], [6.0], open_)))
    cruise = sy.SetpointMode(
        name="cruise", states=states, references=sy.Box([-3.0], [3.0]),
        equilibrium_map=np.array([[0.0], [1.0]]),            # v* = r, p free
        tracked=["v"], A=[[-1.0]], B=[[1.0]],
        disturbance=[(2.0, sy.Box([-0.1], [0.1])),           # larger for the first 2 s
                     (math.inf, sy.Box([-0.05], [0.05]))],
        initial=sy.ProductSet(2).add([1], sy.Box([-3.5], [3.5], open_)), initial_shift="fixed",
        constraints=sy.ProductSet(2).add([1], sy.HPolytope([[1.0], [-1.0]], [6.0, 6.0], open_)))
    fast = sy.SetpointMode(
        name="fast", states=states, references=sy.Box([2.0], [4.0]),
        equilibrium_map=np.array([[0.0], [1.0]]), tracked=["v"], A=[[-0.8]], B=[[1.0]],
        disturbance=sy.Box([-0.05], [0.05]),
        initial=sy.ProductSet(2).add([1], sy.Box([1.5], [4.5], open_)), initial_shift="fixed",
        constraints=sy.ProductSet(2).add([1], sy.Box([1.0], [6.0], open_)))
    return sy.Library(states, [hold, cruise, fast], name="three modes in numpy", step=0.05, horizon=60.0)


def main(out_dir):
    lib = three_mode_library()
    graph = sy.build_graph(lib)
    print(graph)
    for t in graph.transitions:
        print(f"  {t['from']} -> {t['to']}: entry in {t['entry_time']} s")
    for r in graph.rejected:
        print(f"  {r['from']} -/-> {r['to']} ({r['kind']})")

    plan = sy.plan(graph, "hold", "fast", cost="time", start_ref=[0.0])
    print("plan:", " -> ".join(plan["sequence"]), f"(guaranteed by {plan['time_bound']:.3g} s)")
    run = sy.simulate(graph, plan)
    print(f"run: {'completed' if run.completed else 'FAILED'}, switches at {np.round(run.switch_times, 3)} s")
    sweep = sy.sweep(lib, "cruise", "fast", grid=41)
    print("sweep cruise -> fast:", sweep.counts)

    fig, axes = plt.subplots(2, 2, figsize=(12, 8), constrained_layout=True)
    ax = axes[0, 0]
    ax.set_title("initial sets $S_q(r)$ and constraints")
    refs = {step["mode"]: step["r"] for step in plan["references"]}
    view = ((-8.0, 8.0), (-7.0, 7.0))
    syp.plot_set(ax, lib.mode("cruise").constraints, view=view, color="0.85", alpha=0.5, label="$X_{cruise}$")
    for name in lib.modes:
        syp.plot_set(ax, syp.initial_set(lib.mode(name), refs.get(name, [0.0])), view=view,
                     label=f"$S_{{{name}}}$")
    ax.set_xlabel("p")
    ax.set_ylabel("v")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize="small")  # outside: covers no set

    ax = axes[0, 1]
    ax.set_title("tube of hold from $S_{hold}(0)$")
    tube = sy.mode_tube(lib, "hold")
    syp.plot_tube(ax, lib, "hold", [0.0], tube=tube, color="#c6dbef", label="tube (all t)")
    syp.plot_set(ax, syp.initial_set(lib.mode("hold"), [0.0]), color="C0", alpha=0.0, label="$S_{hold}(0)$")
    for t, shade in ((1.0, "#fdae6b"), (2.0, "#e6550d"), (4.0, "#a63603")):
        syp.plot_tube(ax, lib, "hold", [0.0], tube=tube, times=[t], color=shade, label=f"over [{t:g}, {t + lib.step:g}] s")
    ax.set_xlabel("p")
    ax.set_ylabel("v")
    ax.set_aspect("equal")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize="small")

    ax = axes[1, 0]
    ax.set_title("plan " + " → ".join(plan["sequence"]) + ": v(t) and the cruise tube")
    r_cruise = refs["cruise"]
    t_switch = run.switch_times[0]  # cruise starts here
    syp.plot_tube(ax, lib, "cruise", r_cruise, dims=("t", 1), t0=t_switch, color="#fdd0a2",
                  label="tube of cruise from its start")
    syp.plot_plan(ax, lib, plan, run, dims=("t", 1))
    ax.set_xlim(0, run.times[-1])
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize="small")

    ax = axes[1, 1]
    ax.set_title("sweep: is (cruise, r) → (fast, r') consistent?")
    syp.plot_sweep(ax, sweep)

    out = pathlib.Path(out_dir) / "three_modes.png"
    fig.savefig(out, dpi=110, bbox_inches="tight")  # the legends outside the axes included
    print("wrote", out)
    return lib, graph, plan, run, sweep, fig


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
