// switchyard: the command line of the toolkit (docs/graph.md).
//
// Exit codes: 0 success; 1 internal or I/O error; 2 usage error; 3 invalid mode library;
// 4 no plan exists; 5 a given reference was rejected; 6 a simulated run failed (missed a
// switch or violated a constraint).

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <switchyard/graph.hpp>
#include <switchyard/reach/pair_analysis.hpp>
#include <switchyard/sets/containment.hpp>

#if defined(SWITCHYARD_HAVE_HELICOPTER) && __has_include(<switchyard/helicopter/paper.hpp>)
#include <switchyard/helicopter/paper.hpp>
#define SWITCHYARD_PAPER 1
#endif
#if defined(SWITCHYARD_HAVE_FIGURES) && __has_include(<switchyard/figures/paper_figures.hpp>)
#include <switchyard/figures/paper_figures.hpp>
#define SWITCHYARD_PAPER_FIGURES 1
#endif

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;
using switchyard::Box;

namespace {

enum Exit : int { kOk = 0, kInternal = 1, kUsage = 2, kBadLibrary = 3, kNoPlan = 4, kBadReference = 5, kRunFailed = 6 };

struct ExitWith {
  int code;
  std::string message;
};

/// Human-readable output goes to stdout unless a machine-readable output does ("-").
struct Out {
  bool to_stderr = false;
  template <class... A>
  void operator()(fmt::format_string<A...> f, A&&... a) const {
    std::string s = fmt::format(f, std::forward<A>(a)...);
    std::fwrite(s.data(), 1, s.size(), to_stderr ? stderr : stdout);
  }
};

class Progress {
 public:
  explicit Progress(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1) {}
  void operator()(std::size_t done, std::size_t total) {
    if (!enabled_ || total == 0) return;
    const int pct = static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total));
    std::lock_guard lock(mutex_);
    if (pct == last_) return;
    last_ = pct;
    const int bar = pct / 4;
    std::fprintf(stderr, "\r%s [%-25s] %3d%%", label_.c_str(), std::string(static_cast<std::size_t>(bar), '#').c_str(), pct);
    if (pct >= 100) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_ && last_ >= 0 && last_ < 100) std::fprintf(stderr, "\n");
  }

 private:
  std::string label_;
  bool enabled_;
  std::mutex mutex_;
  int last_ = -1;
};

struct AnalysisFlags {
  std::optional<double> step, horizon, pair_horizon;
  std::optional<int> max_order;
  bool product_cover = false;
  void add(CLI::App* app) {
    app->add_option("--step", step, "tube sample spacing in seconds (overrides [analysis] step)")->check(CLI::PositiveNumber);
    app->add_option("--horizon", horizon, "tube horizon in seconds (overrides [analysis] horizon)")->check(CLI::PositiveNumber);
    app->add_option("--pair-horizon", pair_horizon, "latest entry time considered (overrides [analysis] pair_horizon)")
        ->check(CLI::PositiveNumber);
    app->add_option("--max-order", max_order, "zonotope order after reduction (overrides [analysis] max_order)")
        ->check(CLI::Range(1, 1000));
    app->add_flag("--product-cover", product_cover,
                  "beyond the paper: a non-product R^ij contributes a product box inside it as its own pair of submodes");
  }
  sg::BuildOptions options(const sg::ModeLibrary& lib) const {
    sg::AnalysisSettings s = lib.analysis;
    if (step) s.tube.step = *step;
    if (horizon) s.tube.horizon = *horizon;
    if (pair_horizon) s.pair_horizon = *pair_horizon;
    if (max_order) s.tube.max_order = *max_order;
    if (product_cover) s.product_cover = true;
    return sg::BuildOptions::from(s);
  }
};

sg::ModeLibrary load(const std::string& path) {
  try {
    return sg::load_library(path);
  } catch (const sg::LoadError& e) {
    throw ExitWith{kBadLibrary, e.what()};
  }
}

sg::BuiltGraph build(const sg::ModeLibrary& lib, const AnalysisFlags& flags) {
  sg::BuildOptions o = flags.options(lib);
  Progress progress(fmt::format("analysing {} pairs", lib.modes.size() * lib.modes.size()));
  o.progress = [&progress](std::size_t d, std::size_t t) { progress(d, t); };
  sg::BuiltGraph g = sg::build_graph(lib, o);
  progress.finish();
  return g;
}

void write(const std::string& path, const std::string& content) {
  try {
    sg::write_file_atomically(path, content);
  } catch (const std::exception& e) {
    throw ExitWith{kInternal, e.what()};
  }
}

void write(const std::string& path, const std::function<void(std::ostream&)>& content) {
  try {
    sg::write_file_atomically(path, content);
  } catch (const std::exception& e) {
    throw ExitWith{kInternal, e.what()};
  }
}

std::uint32_t mode_index(const sg::ModeLibrary& lib, const std::string& name, const char* flag) {
  try {
    return static_cast<std::uint32_t>(lib.index_of(name));
  } catch (const std::invalid_argument& e) {
    throw ExitWith{kUsage, fmt::format("{}: {}", flag, e.what())};
  }
}

std::optional<Eigen::VectorXd> as_ref(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void print_summary(const Out& out, const sg::ModeLibrary& lib, const sg::BuiltGraph& b, bool verbose) {
  const sg::ConsistentGraph& g = b.graph;
  std::size_t nc = 0, np = 0, nu = 0, cover = 0;
  for (const auto& r : g.rejected) {
    nc += r.kind == sg::RejectionKind::NotConsistent;
    np += r.kind == sg::RejectionKind::NotProduct;
    nu += r.kind == sg::RejectionKind::Unknown;
  }
  for (const auto& t : g.transitions) cover += t.origin == sg::Origin::ProductCover;
  out("library {}: {} modes over [{}]\n", lib.name.empty() ? "(unnamed)" : lib.name, g.modes.size(), fmt::join(lib.states, ", "));
  out("transitions: {} of {} ordered pairs (edge density {:.4f}){}\n", g.transitions.size(), g.modes.size() * g.modes.size(),
      g.edge_density(), cover ? fmt::format(", {} of them product-cover pieces (beyond the paper)", cover) : std::string());
  out("rejected: {} {}, {} {}, {} {}\n", nc, sg::to_string(sg::RejectionKind::NotConsistent), np,
      sg::to_string(sg::RejectionKind::NotProduct), nu, sg::to_string(sg::RejectionKind::Unknown));
  out("submodes: {}, submode links: {}\n", g.submode_count(), g.link_count());
  out("time: tubes {:.3f} s, pairs {:.3f} s, Algorithm 1 graph {:.3f} s\n", b.timings.tubes, b.timings.pairs, b.timings.graph);
  if (!verbose) return;
  for (std::size_t t = 0; t < g.transitions.size(); ++t) {
    const auto& x = g.transitions[t];
    out("  {0} -> {1}: R_{0}^({0},{1}) = {2}, R_{1}^({0},{1}) = {3}, entry in [{4:.4g}, {5:.4g}] s{6}\n", g.modes[x.from], g.modes[x.to],
        sg::format_box(x.from_refs), sg::format_box(x.to_refs), x.entry_lower, x.entry_upper,
        x.origin == sg::Origin::ProductCover ? " [product cover]" : "");
  }
  for (const auto& r : g.rejected) out("  {} -/-> {} ({}): {}\n", g.modes[r.from], g.modes[r.to], sg::to_string(r.kind), r.reason);
}

std::vector<Box> reference_boxes(const sg::ModeLibrary& lib) {
  std::vector<Box> refs;
  for (const auto& m : lib.modes) refs.push_back(m.references);
  return refs;
}

void print_plan(const Out& out, const sg::ConsistentGraph& g, const sg::PlanResult& res) {
  if (res.status != sg::PlanStatus::Found) {
    out("no plan: {}\n", res.message);
    for (const auto& b : res.blocking) out("  blocked by ({}, {}): {}\n", g.modes[b.from], g.modes[b.to], b.reason);
    return;
  }
  const sg::Plan& p = *res.plan;
  std::vector<std::string> seq, subs;
  for (const auto& s : p.steps) seq.push_back(g.modes[s.mode]);
  for (auto s : p.submodes) subs.push_back(g.submode_name(s));
  out("sequence: {} ({} switch{})\n", fmt::join(seq, " -> "), p.switches.size(), p.switches.size() == 1 ? "" : "es");
  if (!subs.empty()) out("submodes: {}\n", fmt::join(subs, " "));
  for (const auto& s : p.steps) out("  r_{} = {}  (allowed: {})\n", g.modes[s.mode], sg::format_vector(s.reference), sg::format_box(s.allowed));
  for (const auto& s : p.switches) out("  switch {} -> {} when {}\n", g.modes[s.from], g.modes[s.to], s.condition);
  if (!p.switches.empty()) out("guaranteed time bound: {:.4g} s\n", p.time_bound);
}

int run(int argc, char** argv) {
  CLI::App app{"switchyard: mode switching synthesis for reachability specifications (Koo, Pappas, Sastry, HSCC 2001)"};
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 internal or I/O error, 2 usage error, 3 invalid mode library, 4 no plan exists,\n"
      "5 a given reference was rejected, 6 a simulated run failed. Output FILE '-' means standard output.");

  // --- graph ----------------------------------------------------------------------------------
  auto* graph_cmd = app.add_subcommand("graph", "build the consistent control mode graph (Algorithm 1) of a mode library");
  std::string lib_path, json_path, dot_path;
  bool verbose = false;
  AnalysisFlags graph_flags;
  graph_cmd->add_option("library", lib_path, "mode library file (TOML)")->required();
  graph_cmd->add_option("--json", json_path, "write the graph as JSON to FILE ('-': stdout)");
  graph_cmd->add_option("--dot", dot_path, "write the graph as Graphviz DOT to FILE ('-': stdout)");
  graph_cmd->add_flag("-v,--verbose", verbose, "list every transition and every rejected pair with its reason (default when N <= 20)");
  graph_flags.add(graph_cmd);

  // --- plan -----------------------------------------------------------------------------------
  auto* plan_cmd = app.add_subcommand("plan", "find a mode sequence from one mode to another");
  std::string from, to, cost = "switches";
  std::vector<double> from_ref, to_ref;
  AnalysisFlags plan_flags;
  plan_cmd->add_option("library", lib_path, "mode library file (TOML)")->required();
  plan_cmd->add_option("--from", from, "start mode")->required();
  plan_cmd->add_option("--to", to, "target mode")->required();
  plan_cmd->add_option("--from-ref", from_ref, "start reference r_S, comma separated (write --from-ref=-1,2 for negatives)")
      ->delimiter(',');
  plan_cmd->add_option("--to-ref", to_ref, "target reference r_F, comma separated")->delimiter(',');
  plan_cmd->add_option("--cost", cost, "switches (fewest switches, BFS) or time (least guaranteed time, Dijkstra)")
      ->check(CLI::IsMember({"switches", "time"}));
  plan_cmd->add_option("--json", json_path, "write the plan as JSON to FILE ('-': stdout)");
  plan_flags.add(plan_cmd);

  // --- sweep ----------------------------------------------------------------------------------
  auto* sweep_cmd = app.add_subcommand("sweep", "sample R^ij on a grid of reference pairs (consistent_switch for each)");
  int grid = 5;
  double extent = 10.0;
  std::string csv_path;
  AnalysisFlags sweep_flags;
  sweep_cmd->add_option("library", lib_path, "mode library file (TOML)")->required();
  sweep_cmd->add_option("--from", from, "mode i")->required();
  sweep_cmd->add_option("--to", to, "mode j")->required();
  sweep_cmd->add_option("--grid", grid, "points per reference coordinate")->check(CLI::Range(1, 1000));
  sweep_cmd->add_option("--extent", extent, "half-width of the window used for an unbounded reference coordinate")
      ->check(CLI::PositiveNumber);
  sweep_cmd->add_option("--csv", csv_path, "write one row per reference pair to FILE ('-': stdout)");
  sweep_flags.add(sweep_cmd);

  // --- simulate -------------------------------------------------------------------------------
  auto* sim_cmd = app.add_subcommand("simulate", "plan, then run the plan on the modes' closed-loop error dynamics (reach::simulate)");
  std::vector<double> x0v;
  int samples = 0;
  std::uint64_t seed = 1;
  AnalysisFlags sim_flags;
  sim_cmd->add_option("library", lib_path, "mode library file (TOML)")->required();
  sim_cmd->add_option("--from", from, "start mode")->required();
  sim_cmd->add_option("--to", to, "target mode")->required();
  sim_cmd->add_option("--from-ref", from_ref, "start reference, comma separated")->delimiter(',');
  sim_cmd->add_option("--to-ref", to_ref, "target reference, comma separated")->delimiter(',');
  sim_cmd->add_option("--cost", cost, "switches or time")->check(CLI::IsMember({"switches", "time"}));
  sim_cmd->add_option("--x0", x0v, "initial state, comma separated (default: the centre of S_from(r_from))")->delimiter(',');
  sim_cmd->add_option("--samples", samples, "also run this many random initial states of S_from(r_from)")->check(CLI::Range(0, 1000000));
  sim_cmd->add_option("--seed", seed, "seed of the random initial states");
  sim_cmd->add_option("--csv", csv_path, "write the trajectory from x0 (t, stage, mode, x...) to FILE ('-': stdout)");
  sim_flags.add(sim_cmd);

  // --- synth ----------------------------------------------------------------------------------
  auto* synth_cmd = app.add_subcommand("synth", "write a synthetic flight-guidance-like mode library (scale tests)");
  std::size_t n_modes = 100;
  std::string out_path = "-";
  bool no_density = false;
  synth_cmd->add_option("--modes", n_modes, "number of modes")->required()->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  synth_cmd->add_option("--seed", seed, "random seed");
  synth_cmd->add_option("-o,--out", out_path, "library file to write ('-': stdout)");
  synth_cmd->add_flag("--no-density", no_density, "do not build the graph to print the edge density");

  // --- check ----------------------------------------------------------------------------------
  auto* check_cmd = app.add_subcommand("check", "load and validate a mode library, print a summary");
  check_cmd->add_option("library", lib_path, "mode library file (TOML)")->required();

  // --- paper ----------------------------------------------------------------------------------
  auto* paper_cmd = app.add_subcommand("paper", "reproduce the paper's helicopter example (figures and results)");
  std::string paper_out = "figures";
  paper_cmd->add_option("--out", paper_out, "output folder");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }

  Out out;
  if (graph_cmd->parsed()) {
    out.to_stderr = json_path == "-" || dot_path == "-";
    const sg::ModeLibrary lib = load(lib_path);
    const sg::BuiltGraph b = build(lib, graph_flags);
    const std::string dot = dot_path.empty() ? std::string() : sg::graph_dot(b.graph);
    print_summary(out, lib, b, verbose || lib.modes.size() <= 20);
    // (streamed: the JSON of a large graph is GBs)
    if (!json_path.empty()) write(json_path, [&](std::ostream& os) { sg::write_graph_json(b.graph, os); });
    if (!dot_path.empty()) write(dot_path, dot);
    return kOk;
  }
  if (plan_cmd->parsed() || sim_cmd->parsed()) {
    const bool sim = sim_cmd->parsed();
    out.to_stderr = json_path == "-" || csv_path == "-";
    const sg::ModeLibrary lib = load(lib_path);
    sg::PlanRequest req;
    req.from = mode_index(lib, from, "--from");
    req.to = mode_index(lib, to, "--to");
    req.from_ref = as_ref(from_ref);
    req.to_ref = as_ref(to_ref);
    req.cost = cost == "time" ? sg::Cost::Time : sg::Cost::Switches;
    for (auto [r, m, flag] : {std::tuple{&req.from_ref, req.from, "--from-ref"}, std::tuple{&req.to_ref, req.to, "--to-ref"}}) {
      if (*r && (*r)->size() != lib.modes[m].reference_dim()) {
        throw ExitWith{kUsage, fmt::format("{}: mode {} has {} reference components, {} given", flag, lib.modes[m].name,
                                           lib.modes[m].reference_dim(), (*r)->size())};
      }
    }
    const sg::BuiltGraph b = build(lib, sim ? sim_flags : plan_flags);
    const sg::Planner planner(b.graph, reference_boxes(lib));
    const auto t0 = std::chrono::steady_clock::now();
    const sg::PlanResult res = planner.plan(req);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    print_plan(out, b.graph, res);
    out("(graph built in {:.3f} s, plan query {:.1f} us)\n", b.timings.tubes + b.timings.pairs + b.timings.graph, us);
    if (!sim) {
      if (!json_path.empty()) write(json_path, sg::plan_json(b.graph, req, res));
      return res.status == sg::PlanStatus::Found ? kOk : res.status == sg::PlanStatus::NoPath ? kNoPlan : kBadReference;
    }
    if (res.status != sg::PlanStatus::Found) return res.status == sg::PlanStatus::NoPath ? kNoPlan : kBadReference;
    const sg::Plan& p = *res.plan;
    const sr::SetpointMode& start = lib.modes[req.from];
    Eigen::VectorXd x0;
    if (!x0v.empty()) {
      x0 = Eigen::Map<const Eigen::VectorXd>(x0v.data(), static_cast<Eigen::Index>(x0v.size()));
      if (x0.size() != start.state_dim()) throw ExitWith{kUsage, fmt::format("--x0: expected {} numbers", start.state_dim())};
      if (!sg::in_initial_set(start, p.steps.front().reference, x0)) {
        throw ExitWith{kBadReference, fmt::format("--x0 {} is not in S_{}({}); the guarantee starts there", sg::format_vector(x0),
                                                  start.name, sg::format_vector(p.steps.front().reference))};
      }
    } else {
      if (std::any_of(start.initial_base.blocks().begin(), start.initial_base.blocks().end(),
                      [](const auto& e) { return std::holds_alternative<switchyard::HPolytope>(e.set); })) {
        throw ExitWith{kUsage, "the start mode's initial set has an H-polytope block: give --x0"};
      }
      x0 = sg::sample_initial_state(start, p.steps.front().reference, nullptr);
    }
    sg::ExecuteOptions eo;
    const sr::SimulationResult run0 = sg::execute_plan(lib, p, x0, eo);
    out("run from x0 = {}: {} ({})\n", sg::format_vector(x0), run0.completed ? "completed" : "FAILED", run0.message);
    for (std::size_t k = 0; k < run0.switch_times.size(); ++k) {
      out("  switch {} -> {} at t = {:.4f} s\n", lib.modes[p.steps[k].mode].name, lib.modes[p.steps[k + 1].mode].name, run0.switch_times[k]);
    }
    bool ok = run0.completed;
    if (samples > 0) {
      std::vector<Eigen::VectorXd> xs;
      std::mt19937_64 rng(seed);
      for (int s = 0; s < samples; ++s) xs.push_back(sg::sample_initial_state(start, p.steps.front().reference, &rng));
      std::atomic<int> good{0};
      eo.simulation.record = false;
      tbb::parallel_for(0, samples, [&](int s) {
        if (sg::execute_plan(lib, p, xs[static_cast<std::size_t>(s)], eo).completed) ++good;
      });
      out("{} of {} random initial states completed the plan\n", good.load(), samples);
      ok = ok && good.load() == samples;
    }
    if (!csv_path.empty()) {
      std::string csv = "t,stage,mode";
      for (const auto& s : lib.states) csv += "," + s;
      csv += "\n";
      for (std::size_t k = 0; k < run0.times.size(); ++k) {
        const std::size_t st = run0.stage_of_sample[k];
        csv += fmt::format("{},{},{}", run0.times[k], st, lib.modes[p.steps[st].mode].name);
        for (Eigen::Index i = 0; i < run0.states[k].size(); ++i) csv += fmt::format(",{}", run0.states[k](i));
        csv += "\n";
      }
      write(csv_path, csv);
    }
    return ok ? kOk : kRunFailed;
  }
  if (sweep_cmd->parsed()) {
    out.to_stderr = csv_path == "-";
    const sg::ModeLibrary lib = load(lib_path);
    const std::uint32_t i = mode_index(lib, from, "--from"), j = mode_index(lib, to, "--to");
    const sr::SetpointMode& mi = lib.modes[i];
    const sr::SetpointMode& mj = lib.modes[j];
    const sg::BuildOptions o = sweep_flags.options(lib);
    const sr::ModeTube tube = sr::mode_tube(mi, o.tube);
    const sr::PairAnalysis pa = sr::analyse_pair(mi, mj, tube, o.pair);
    const Eigen::Index di = mi.reference_dim(), dj = mj.reference_dim(), d = di + dj;
    double total = 1;
    for (Eigen::Index k = 0; k < d; ++k) total *= grid;
    if (total > 1e6) throw ExitWith{kUsage, fmt::format("--grid {}: {}^{} = {} reference pairs is more than 10^6", grid, grid, d, total)};
    auto axis = [&](const Box& R, Eigen::Index k, int g) {
      double lo = R.lower()(k), hi = R.upper()(k);
      if (!std::isfinite(lo) && !std::isfinite(hi)) {
        lo = -extent;
        hi = extent;
      } else if (!std::isfinite(lo)) {
        lo = hi - 2 * extent;
      } else if (!std::isfinite(hi)) {
        hi = lo + 2 * extent;
      }
      if (R.boundary() == switchyard::Boundary::Open) {
        const double e = (hi - lo) * 1e-6;
        lo += e;
        hi -= e;
      }
      return grid == 1 ? (lo + hi) / 2 : lo + (hi - lo) * g / (grid - 1);
    };
    const auto count = static_cast<std::size_t>(total);
    std::vector<sr::ConsistencyResult> results(count);
    std::vector<Eigen::VectorXd> ri(count), rj(count);
    Progress progress(fmt::format("sweeping {} reference pairs", count));
    std::atomic<std::size_t> done{0};
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t c) {
      std::size_t rest = c;
      Eigen::VectorXd a(di), bb(dj);
      for (Eigen::Index k = 0; k < d; ++k) {
        const int gk = static_cast<int>(rest % static_cast<std::size_t>(grid));
        rest /= static_cast<std::size_t>(grid);
        if (k < di) {
          a(k) = axis(mi.references, k, gk);
        } else {
          bb(k - di) = axis(mj.references, k - di, gk);
        }
      }
      results[c] = sr::consistent_switch(mi, mj, a, bb, tube, {o.pair.horizon});
      ri[c] = a;
      rj[c] = bb;
      progress(++done, count);
    });
    progress.finish();
    std::size_t nc = 0, nn = 0, nu = 0;
    std::string csv;
    for (Eigen::Index k = 0; k < di; ++k) csv += fmt::format("r_{}_{},", mi.name, k);
    for (Eigen::Index k = 0; k < dj; ++k) csv += fmt::format("r_{}_{},", mj.name, k);
    csv += "verdict,entry_lower,entry_upper\n";
    for (std::size_t c = 0; c < count; ++c) {
      const auto& r = results[c];
      const char* v = sr::to_string(r.verdict);
      nc += r.verdict == sr::Consistency::Consistent;
      nn += r.verdict == sr::Consistency::NotConsistent;
      nu += r.verdict == sr::Consistency::Unknown;
      for (Eigen::Index k = 0; k < di; ++k) csv += fmt::format("{},", ri[c](k));
      for (Eigen::Index k = 0; k < dj; ++k) csv += fmt::format("{},", rj[c](k));
      csv += fmt::format("{},{},{}\n", v, r.entry_lower, r.entry_upper);
    }
    out("sweep ({}, {}): {} reference pairs: {} {}, {} {}, {} {}\n", mi.name, mj.name, count, nc,
        sr::to_string(sr::Consistency::Consistent), nn, sr::to_string(sr::Consistency::NotConsistent), nu,
        sr::to_string(sr::Consistency::Unknown));
    const char* shape = sr::to_string(pa.shape);
    out("analyse_pair: R^ij is {}{}: {}\n", shape,
        pa.from_refs && pa.to_refs ? fmt::format(" ({} x {})", sg::format_box(*pa.from_refs), sg::format_box(*pa.to_refs)) : std::string(),
        pa.reason);
    if (!csv_path.empty()) write(csv_path, csv);
    return kOk;
  }
  if (synth_cmd->parsed()) {
    out.to_stderr = out_path == "-";
    const sg::ModeLibrary lib = sg::synthetic_library(n_modes, seed);
    const std::string text = sg::library_to_toml(lib);
    if (!no_density) {
      const sg::BuiltGraph b = build(lib, AnalysisFlags{});
      out("synthetic library: {} modes, seed {}: {} transitions, edge density {:.4f}, {} submodes, {} links\n", n_modes, seed,
          b.graph.transitions.size(), b.graph.edge_density(), b.graph.submode_count(), b.graph.link_count());
      out("time: tubes {:.3f} s, pairs {:.3f} s, graph {:.3f} s\n", b.timings.tubes, b.timings.pairs, b.timings.graph);
    } else {
      out("synthetic library: {} modes, seed {}\n", n_modes, seed);
    }
    write(out_path, text);
    return kOk;
  }
  if (check_cmd->parsed()) {
    const sg::ModeLibrary lib = load(lib_path);
    out("{}: {} modes over [{}]: {}\n", lib_path, lib.modes.size(), fmt::join(lib.states, ", "), fmt::join(lib.mode_names(), ", "));
    return kOk;
  }
  if (paper_cmd->parsed()) {
#ifdef SWITCHYARD_PAPER
    const int rc = switchyard::helicopter::run_paper(paper_out);
#ifdef SWITCHYARD_PAPER_FIGURES
    // The figures are drawn from the computed data whatever the table says; the exit code
    // still reports rows that do not match the paper (run_paper's non-zero status).
    const int figures_rc = switchyard::figures::write_paper_figures(paper_out);
    return rc != 0 ? rc : figures_rc;
#endif
    return rc;
#else
    throw ExitWith{kInternal, "this switchyard was built without the helicopter example (apps/helicopter)"};
#endif
  }
  return kUsage;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const ExitWith& e) {
    std::fprintf(stderr, "switchyard: %s\n", e.message.c_str());
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "switchyard: internal error: %s\n", e.what());
    return kInternal;
  }
}
