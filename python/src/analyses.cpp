// The analyses for Python: build_graph -> Graph, plan, sweep, simulate. Every result that the
// command line writes as JSON comes from the same C++ export function (graph_json, plan_json)
// parsed by Python's json module, so the field names are the JSON's by construction. Long
// computations release the GIL and stop on Ctrl-C (interruptible.hpp).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <switchyard/graph.hpp>
#include <switchyard/graph/guard_export.hpp>
#include <switchyard/graph/guard_export_c.hpp>
#include <switchyard/graph/result_store.hpp>
#include <switchyard/graph/stored_build.hpp>
#include <switchyard/graph/synth.hpp>
#include <switchyard/supervisor/guard_file.hpp>
#include <switchyard/supervisor/supervisor.hpp>
#include <switchyard/reach/cancelled.hpp>
#include <switchyard/reach/sweep.hpp>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "settings_overrides.hpp"

namespace py = pybind11;

namespace switchyard::python {

namespace {

py::object parse_json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

/// A built graph with the library it was built from (plans need the modes' reference sets,
/// runs need the modes). Held by shared_ptr: the planner points into `built`.
struct Graph {
  graph::ModeLibrary library;
  graph::BuiltGraph built;
  std::optional<graph::StoreStats> store_stats;  ///< with a store: what was read and computed
  std::unique_ptr<graph::Planner> planner;
  py::object json;  ///< graph_json parsed, made on first use

  const py::dict& fields() {
    if (!json) json = parse_json(graph::graph_json(built.graph));
    return reinterpret_cast<const py::dict&>(json);
  }
};

/// Progress on Python's sys.stderr (so that notebooks show it), or a callable(done, total).
struct ProgressReport {
  std::atomic<std::size_t> done{0}, total{0};
  py::object target;  ///< False/None: none; True: a bar on sys.stderr; else a callable
  int last = -1;
  void poll() {
    const std::size_t t = total.load(), d = done.load();
    if (t == 0 || target.is_none() || (py::isinstance<py::bool_>(target) && !target.cast<bool>())) return;
    if (!py::isinstance<py::bool_>(target)) {
      target(d, t);
      return;
    }
    const int pct = static_cast<int>(100.0 * static_cast<double>(d) / static_cast<double>(t));
    if (pct == last) return;
    last = pct;
    py::module_::import("sys").attr("stderr").attr("write")(
        fmt::format("\ranalysing {} pairs [{:<25}] {:3d}%{}", t, std::string(static_cast<std::size_t>(pct / 4), '#'), pct, pct >= 100 ? "\n" : ""));
  }
};

/// Where build_graph keeps its results between runs: a store file, and the root label it
/// records for gc (default "python:" and the library's name).
struct StoreUse {
  std::optional<std::filesystem::path> path;
  bool rebuild = false;
  std::optional<std::string> root;
};

std::shared_ptr<Graph> build(const graph::ModeLibrary& lib, const py::object& progress, const Overrides& o, const StoreUse& store) {
  auto g = std::make_shared<Graph>();
  g->library = lib;
  graph::BuildOptions options = graph::BuildOptions::from(o.apply(lib));
  ProgressReport report;
  report.target = progress;
  options.progress = [&report](std::size_t d, std::size_t t) {
    report.total = t;
    report.done = d;
  };
  std::optional<graph::ResultStore> results;
  if (store.path) {
    graph::ResultStore::Options so;
    so.rebuild = store.rebuild;
    results.emplace(*store.path, so);
  }
  const std::string root = store.root.value_or("python:" + lib.name);
  g->built = run_interruptible<graph::BuiltGraph>(
      [&](const std::atomic<bool>* cancel) {
        graph::BuildOptions oc = options;
        oc.cancel = cancel;
        if (!results) return graph::build_graph(g->library, oc);
        graph::StoredBuild sb = graph::build_graph_with_store(g->library, oc, *results, root);
        g->store_stats = sb.stats;
        return std::move(sb.built);
      },
      [&report] { report.poll(); });
  report.poll();
  std::vector<Box> refs;
  for (const auto& m : g->library.modes) refs.push_back(m.references);
  g->planner = std::make_unique<graph::Planner>(g->built.graph, std::move(refs));
  return g;
}

graph::Cost cost_of(const std::string& cost) {
  if (cost == "switches") return graph::Cost::Switches;
  if (cost == "time") return graph::Cost::Time;
  throw std::invalid_argument(fmt::format("plan: cost must be \"switches\" or \"time\", found \"{}\"", cost));
}

graph::PlanRequest plan_request(const Graph& g, const std::string& start, const std::string& target, const std::string& cost,
                                std::optional<Eigen::VectorXd> start_ref, std::optional<Eigen::VectorXd> target_ref) {
  graph::PlanRequest req;
  req.from = static_cast<std::uint32_t>(g.library.index_of(start));
  req.to = static_cast<std::uint32_t>(g.library.index_of(target));
  req.cost = cost_of(cost);
  req.from_ref = std::move(start_ref);
  req.to_ref = std::move(target_ref);
  for (const auto& [r, mode, what] : {std::tuple{&req.from_ref, req.from, "start_ref"}, std::tuple{&req.to_ref, req.to, "target_ref"}}) {
    const auto& md = g.library.modes[mode];
    if (*r && (*r)->size() != md.reference_dim()) {
      throw std::invalid_argument(fmt::format("plan: {}: mode {} has {} reference components, {} given", what, md.name, md.reference_dim(), (*r)->size()));
    }
  }
  return req;
}

py::object plan(Graph& g, const std::string& start, const std::string& target, const std::string& cost,
                std::optional<Eigen::VectorXd> start_ref, std::optional<Eigen::VectorXd> target_ref) {
  const graph::PlanRequest req = plan_request(g, start, target, cost, std::move(start_ref), std::move(target_ref));
  const graph::PlanResult res = g.planner->plan(req);
  return parse_json(graph::plan_json(g.built.graph, req, res));
}

/// One run of a plan: reach::SimulationResult with numpy arrays.
struct Run {
  Eigen::VectorXd times;
  Eigen::MatrixXd states;  ///< samples x n
  std::vector<std::size_t> stage_of_sample;
  std::vector<std::string> modes;  ///< the mode of each stage
  Eigen::VectorXd switch_times;
  Eigen::MatrixXd switch_states;
  bool completed = false;
  std::string message;
  std::optional<double> violation_time;
  Eigen::VectorXd x0;
};

/// The C++ plan behind a plan dict: planned again from its task (planning is deterministic),
/// and refused unless it gives the same dict (a dict edited by hand, or of another graph).
graph::Plan plan_of(Graph& g, const py::dict& plan_dict) {
  const py::dict task = plan_dict["task"];
  std::optional<Eigen::VectorXd> fr, tr;
  if (task.contains("from_ref")) fr = task["from_ref"].cast<Eigen::VectorXd>();
  if (task.contains("to_ref")) tr = task["to_ref"].cast<Eigen::VectorXd>();
  const graph::PlanRequest req =
      plan_request(g, task["from"].cast<std::string>(), task["to"].cast<std::string>(), plan_dict["cost"].cast<std::string>(), fr, tr);
  const graph::PlanResult res = g.planner->plan(req);
  if (!parse_json(graph::plan_json(g.built.graph, req, res)).equal(plan_dict)) {
    throw std::invalid_argument("simulate: the plan is not one that plan() returns for this graph (planned again from its task, it differs)");
  }
  if (res.status != graph::PlanStatus::Found) throw std::invalid_argument(fmt::format("simulate: the plan was not found: {}", res.message));
  return *res.plan;
}

Run simulate(Graph& g, const py::dict& plan_dict, std::optional<Eigen::VectorXd> x0_given, double output_step, double slack) {
  const graph::Plan p = plan_of(g, plan_dict);
  const reach::SetpointMode& start = g.library.modes[p.steps.front().mode];
  const Eigen::VectorXd& r = p.steps.front().reference;
  Eigen::VectorXd x0;
  if (!x0_given) {
    x0 = graph::default_start_state(start, r);
  } else {
    x0 = std::move(*x0_given);
    if (x0.size() != start.state_dim()) throw std::invalid_argument(fmt::format("simulate: x0: expected {} numbers, found {}", start.state_dim(), x0.size()));
    if (!graph::in_initial_set(start, r, x0)) {
      throw std::invalid_argument(fmt::format("simulate: x0 {} is not in S_{}({}); the guarantee starts there", graph::format_vector(x0), start.name,
                                              graph::format_vector(r)));
    }
  }
  graph::ExecuteOptions eo;
  eo.simulation.output_step = output_step;
  eo.slack = slack;
  const reach::SimulationResult sim = run_interruptible<reach::SimulationResult>([&](const std::atomic<bool>* cancel) {
    graph::ExecuteOptions oc = eo;
    oc.simulation.cancel = cancel;
    return graph::execute_plan(g.library, p, x0, oc);
  });
  Run run;
  const auto n = static_cast<Eigen::Index>(x0.size());
  run.times = Eigen::Map<const Eigen::VectorXd>(sim.times.data(), static_cast<Eigen::Index>(sim.times.size()));
  run.states.resize(static_cast<Eigen::Index>(sim.states.size()), n);
  for (std::size_t k = 0; k < sim.states.size(); ++k) run.states.row(static_cast<Eigen::Index>(k)) = sim.states[k].transpose();
  run.stage_of_sample = sim.stage_of_sample;
  for (const auto& s : p.steps) run.modes.push_back(g.library.modes[s.mode].name);
  run.switch_times = Eigen::Map<const Eigen::VectorXd>(sim.switch_times.data(), static_cast<Eigen::Index>(sim.switch_times.size()));
  run.switch_states.resize(static_cast<Eigen::Index>(sim.switch_states.size()), n);
  for (std::size_t k = 0; k < sim.switch_states.size(); ++k) run.switch_states.row(static_cast<Eigen::Index>(k)) = sim.switch_states[k].transpose();
  run.completed = sim.completed;
  run.message = sim.message;
  if (sim.violation) run.violation_time = sim.violation->time;
  run.x0 = x0;
  return run;
}

/// Sweep results with the reference points as arrays.
struct Sweep {
  reach::SweepResult result;
  Eigen::MatrixXd from_refs, to_refs;  ///< points x m_i, points x m_j
};


Sweep sweep(const graph::ModeLibrary& lib, const std::string& from_mode, const std::string& to_mode, int grid, double extent,
            const Overrides& o) {
  if (grid < 1 || grid > 1000) throw std::invalid_argument(fmt::format("sweep: grid must be in [1, 1000], found {}", grid));
  if (!(std::isfinite(extent) && extent > 0)) throw std::invalid_argument(fmt::format("sweep: extent must be a finite number > 0, found {}", extent));
  const reach::SetpointMode& mi = lib.modes[lib.index_of(from_mode)];
  const reach::SetpointMode& mj = lib.modes[lib.index_of(to_mode)];
  const Eigen::Index d = mi.reference_dim() + mj.reference_dim();
  const double total = std::pow(static_cast<double>(grid), static_cast<double>(d));
  if (total > 1e6) throw std::invalid_argument(fmt::format("sweep: grid {}: {}^{} = {:.4g} reference pairs is more than 10^6", grid, grid, d, total));
  const graph::BuildOptions bo = graph::BuildOptions::from(o.apply(lib));
  reach::SweepOptions so;
  so.points = {grid};
  so.from_box = reach::sweep_window(mi.references, extent);
  so.to_box = reach::sweep_window(mj.references, extent);
  so.unbounded_cap = std::numeric_limits<double>::infinity();
  so.horizon = bo.pair.horizon;
  so.progress = false;
  Sweep out;
  out.result = run_interruptible<reach::SweepResult>([&](const std::atomic<bool>* cancel) {
    const reach::ModeTube tube = reach::mode_tube(mi, bo.tube);
    reach::SweepOptions sc = so;
    sc.cancel = cancel;
    return reach::sweep(mi, mj, tube, sc);
  });
  const auto count = static_cast<Eigen::Index>(out.result.total);
  out.from_refs.resize(count, mi.reference_dim());
  out.to_refs.resize(count, mj.reference_dim());
  Eigen::VectorXd ri(mi.reference_dim()), rj(mj.reference_dim());
  for (Eigen::Index c = 0; c < count; ++c) {
    out.result.point(static_cast<std::size_t>(c), ri, rj);
    out.from_refs.row(c) = ri.transpose();
    out.to_refs.row(c) = rj.transpose();
  }
  return out;
}

/// The supervisor's guard table of a plan (a dict from plan(), verified by plan_of) or, with
/// None, of every transition of the graph, as `switchyard export` builds it.
supervisor::Supervisor guard_supervisor(Graph& g, const py::object& plan_dict) {
  if (plan_dict.is_none()) return supervisor::Supervisor(graph::guard_table(g.library.modes, g.built.graph));
  return supervisor::Supervisor(graph::guard_table(g.library.modes, plan_of(g, plan_dict.cast<py::dict>())));
}

void bind_graph(py::module_& m) {
  py::class_<Graph, std::shared_ptr<Graph>>(m, "Graph",
                                            "The consistent control mode graph of a library (Algorithm 1). The lists hold dicts with the\n"
                                            "field names of `switchyard graph --json` (docs/graph.md); null bounds (unbounded) are None.")
      .def_property_readonly("modes", [](Graph& g) { return g.fields()["modes"]; })
      .def_property_readonly("transitions", [](Graph& g) { return g.fields()["transitions"]; })
      .def_property_readonly("rejected", [](Graph& g) { return g.fields()["rejected"]; })
      .def_property_readonly("submodes", [](Graph& g) { return g.fields()["submodes"]; })
      .def_property_readonly("links", [](Graph& g) { return g.fields()["links"]; })
      .def_property_readonly("summary", [](Graph& g) { return g.fields()["summary"]; })
      .def_property_readonly("library", [](const Graph& g) -> const graph::ModeLibrary& { return g.library; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("store_stats", [](const Graph& g) -> py::object {
        if (!g.store_stats) return py::none();
        py::dict d;
        d["tubes_computed"] = g.store_stats->tubes_computed;
        d["tubes_read"] = g.store_stats->tubes_read;
        d["pairs_computed"] = g.store_stats->pairs_computed;
        d["pairs_read"] = g.store_stats->pairs_read;
        return d;
      }, "with a store: the tubes and pairs computed and read (None without one)")
      .def_property_readonly("timings", [](const Graph& g) {
        const auto& t = g.built.timings;
        py::dict d;
        d["tubes"] = t.tubes;
        d["pairs"] = t.pairs;
        d["graph"] = t.graph;
        return d;
      }, "wall-clock seconds of each stage")
      .def(
          "to_json",
          [](const Graph& g, std::optional<std::filesystem::path> path) -> py::object {
            if (!path) return py::str(graph::graph_json(g.built.graph));
            graph::write_file_atomically(*path, [&](std::ostream& os) { graph::write_graph_json(g.built.graph, os); });
            return py::none();
          },
          py::arg("path") = py::none(),
          "The graph JSON of `switchyard graph --json`, byte for byte: written to path (all or nothing), or returned as a string.")
      .def("to_dot", [](const Graph& g) { return graph::graph_dot(g.built.graph); }, "Graphviz DOT, as `switchyard graph --dot`.")
      .def(
          "guards",
          [](Graph& g, const py::object& plan_dict) { return supervisor::format_guard_file(guard_supervisor(g, plan_dict).table()); },
          py::arg("plan") = py::none(),
          "The on-line supervisor's guard file (docs/supervisor.md) of a plan (a dict from plan()) or, with None, of every\n"
          "transition: the NAME.guards of `switchyard export --lang guards`.")
      .def(
          "guard_c_code",
          [](Graph& g, const py::object& plan_dict, const std::string& name) {
            const supervisor::Supervisor sup = guard_supervisor(g, plan_dict);
            const graph::CGuardCode code = graph::guard_c_code(sup.table(), name);
            py::dict d;
            d["header"] = code.header;
            d["source"] = code.source;
            return d;
          },
          py::arg("plan") = py::none(), py::arg("name") = "sy_guards",
          "The guards as C99, {\"header\": NAME.h, \"source\": NAME.c}, as `switchyard export --lang c`.")
      .def("__repr__", [](const Graph& g) {
        return fmt::format("Graph(modes={}, transitions={}, rejected={}, links={})", g.built.graph.mode_count(), g.built.graph.transitions.size(),
                           g.built.graph.rejected.size(), g.built.graph.link_count());
      });
  m.def(
      "build_graph",
      [](const graph::ModeLibrary& lib, const py::object& progress, std::optional<double> step, std::optional<double> horizon,
         std::optional<double> pair_horizon, std::optional<int> max_order, std::optional<bool> product_cover,
         std::optional<std::filesystem::path> store, bool rebuild_store, std::optional<std::string> store_root) {
        return build(lib, progress, {step, horizon, pair_horizon, max_order, product_cover}, {std::move(store), rebuild_store, std::move(store_root)});
      },
      py::arg("lib"), py::arg("progress") = false, py::kw_only(), py::arg("step") = py::none(), py::arg("horizon") = py::none(),
      py::arg("pair_horizon") = py::none(), py::arg("max_order") = py::none(), py::arg("product_cover") = py::none(),
      py::arg("store") = py::none(), py::arg("rebuild_store") = false, py::arg("store_root") = py::none(),
      "Algorithm 1 on the library: tubes, every ordered pair, the graph. Runs without the GIL; Ctrl-C stops it\n"
      "(KeyboardInterrupt). progress: True for a bar on sys.stderr, or a callable(done, total). The keyword\n"
      "arguments override the library's [analysis] settings, as the command line's flags do.\n"
      "store: a result store file (SQLite, `switchyard graph --store`): only the tubes and pairs it lacks are computed,\n"
      "the graph is the same bit for bit; rebuild_store starts it afresh; store_root is the label recorded for\n"
      "store_gc (default \"python:\" + the library's name). StoreError for an unusable store.");
  m.def(
      "synthetic_library",
      [](std::size_t modes, std::uint64_t seed, int channels, const std::string& hold_set, double disturbance) {
        if (hold_set != "disc" && hold_set != "square")
          throw std::invalid_argument(fmt::format("synthetic_library: hold_set must be 'disc' or 'square', got '{}'", hold_set));
        return graph::synthetic_library(modes, seed, graph::SynthOptions{channels, hold_set == "disc", disturbance});
      },
      py::arg("modes"), py::arg("seed") = 1, py::kw_only(), py::arg("channels") = 2, py::arg("hold_set") = "disc",
      py::arg("disturbance") = 0.01,
      "A synthetic flight-guidance-like library of `modes` modes (`switchyard synth`): `channels` guidance channels\n"
      "besides speed (1-4), holds starting in a disc or a square, a disturbance box of that half-width.");
  m.def("plan", &plan, py::arg("graph"), py::arg("start"), py::arg("target"), py::arg("cost") = "switches",
        py::arg("start_ref") = py::none(), py::arg("target_ref") = py::none(),
        "A mode sequence from start to target: the dict of `switchyard plan --json` (found, sequence, references, switches, ...).");
}

void bind_run_and_sweep(py::module_& m) {
  py::class_<Run>(m, "Run", "A simulated run of a plan. Unpacks as (times, states).")
      .def_readonly("times", &Run::times)
      .def_readonly("states", &Run::states, "samples x n")
      .def_readonly("stage_of_sample", &Run::stage_of_sample)
      .def_readonly("modes", &Run::modes, "the mode of each stage (the plan's sequence)")
      .def_readonly("switch_times", &Run::switch_times)
      .def_readonly("switch_states", &Run::switch_states)
      .def_readonly("completed", &Run::completed)
      .def_readonly("message", &Run::message)
      .def_readonly("violation_time", &Run::violation_time)
      .def_readonly("x0", &Run::x0)
      .def("__iter__", [](const Run& r) { return py::iter(py::make_tuple(r.times, r.states)); });
  m.def("simulate", &simulate, py::arg("graph"), py::arg("plan"), py::arg("x0") = py::none(), py::kw_only(),
        py::arg("output_step") = 0.01, py::arg("slack") = 1.0,
        "Runs a plan (a dict from plan()) on the modes' closed-loop error dynamics, switching when the supervisor\n"
        "permits, as `switchyard simulate`: x0 defaults to S_start(r_start)'s blocks at 90 % of their extent along their last coordinate (not the equilibrium). Returns a Run.\n"
        "Runs without the GIL; Ctrl-C stops it (KeyboardInterrupt).");

  py::class_<Sweep>(m, "SweepResult", "R^ij sampled on a grid: one row per reference pair.")
      .def_property_readonly("from_mode", [](const Sweep& s) { return s.result.from_mode; })
      .def_property_readonly("to_mode", [](const Sweep& s) { return s.result.to_mode; })
      .def_readonly("from_refs", &Sweep::from_refs, "points x m_i: r_i of each point")
      .def_readonly("to_refs", &Sweep::to_refs, "points x m_j: r_j of each point")
      .def_property_readonly("verdicts", [](const Sweep& s) {
        py::list names;
        for (auto v : s.result.verdict) names.append(reach::to_string(v));
        return py::module_::import("numpy").attr("array")(names);
      }, "\"consistent\", \"not-consistent\" or \"unknown\" for each point")
      .def_property_readonly("entry_lower", [](const Sweep& s) { return py::array_t<float>(static_cast<py::ssize_t>(s.result.entry_lower.size()), s.result.entry_lower.data()); },
                             "entry-time lower bounds (float32, rounded down)")
      .def_property_readonly("entry_upper", [](const Sweep& s) { return py::array_t<float>(static_cast<py::ssize_t>(s.result.entry_upper.size()), s.result.entry_upper.data()); },
                             "entry-time upper bounds t* (float32, rounded up)")
      .def_property_readonly("axes", [](const Sweep& s) { return s.result.axes; }, "grid values per axis (from axes, then to axes)")
      .def_property_readonly("counts", [](const Sweep& s) {
        py::dict d;
        d["total"] = s.result.total;
        d["consistent"] = s.result.consistent;
        d["not_consistent"] = s.result.not_consistent;
        d["unknown"] = s.result.unknown;
        return d;
      })
      .def_property_readonly("seconds", [](const Sweep& s) { return s.result.seconds; });
  m.def(
      "sweep",
      [](const graph::ModeLibrary& lib, const std::string& from_mode, const std::string& to_mode, int grid, double extent,
         std::optional<double> step, std::optional<double> horizon, std::optional<double> pair_horizon, std::optional<int> max_order) {
        return sweep(lib, from_mode, to_mode, grid, extent, {step, horizon, pair_horizon, max_order, std::nullopt});
      },
      py::arg("lib"), py::arg("from_mode"), py::arg("to_mode"), py::arg("grid") = 5, py::kw_only(), py::arg("extent") = 10.0,
      py::arg("step") = py::none(), py::arg("horizon") = py::none(), py::arg("pair_horizon") = py::none(), py::arg("max_order") = py::none(),
      "The consistency test on a grid of grid points per reference coordinate, over the same window as `switchyard sweep`\n"
      "(unbounded sides cut at +-extent). Runs without the GIL; Ctrl-C stops it.");
}

}  // namespace

void bind_analyses(py::module_& m) {
  bind_graph(m);
  bind_run_and_sweep(m);
}

}  // namespace switchyard::python
