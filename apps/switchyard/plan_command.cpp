// switchyard plan and switchyard simulate: a mode sequence from one mode to another, and its
// run on the modes' closed-loop error dynamics.

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <tuple>
#include <variant>

#include <tbb/parallel_for.h>

#include "cli.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;

namespace {

struct PlanArgs {
  std::string library, from, to, cost = "switches", disturbance = "none";
  std::optional<std::string> json, csv;
  std::vector<double> from_ref, to_ref, x0;
  int samples = 0;
  std::uint64_t seed = 1;
  AnalysisFlags analysis;
};

void add_plan_options(CLI::App* cmd, PlanArgs& a) {
  cmd->add_option("library", a.library, "mode library file (TOML)")->required();
  cmd->add_option("--from", a.from, "start mode")->required();
  cmd->add_option("--to", a.to, "target mode")->required();
  cmd->add_option("--from-ref", a.from_ref, "start reference r_S, comma separated (write --from-ref=-1,2 for negatives)")
      ->delimiter(',')
      ->check(kFinite);
  cmd->add_option("--to-ref", a.to_ref, "target reference r_F, comma separated")->delimiter(',')->check(kFinite);
  cmd->add_option("--cost", a.cost, "switches (fewest switches, BFS) or time (least guaranteed time, Dijkstra)")
      ->check(CLI::IsMember({"switches", "time"}));
  a.analysis.add(cmd);
}

sg::PlanRequest plan_request(const sg::ModeLibrary& lib, const PlanArgs& a) {
  sg::PlanRequest req;
  req.from = mode_index(lib, a.from, "--from");
  req.to = mode_index(lib, a.to, "--to");
  req.from_ref = as_vector(a.from_ref);
  req.to_ref = as_vector(a.to_ref);
  req.cost = a.cost == "time" ? sg::Cost::Time : sg::Cost::Switches;
  for (auto [r, m, flag] : {std::tuple{&req.from_ref, req.from, "--from-ref"}, std::tuple{&req.to_ref, req.to, "--to-ref"}}) {
    if (*r && (*r)->size() != lib.modes[m].reference_dim()) {
      throw ExitWith{kUsage, fmt::format("{}: mode {} has {} reference components, {} given", flag, lib.modes[m].name,
                                         lib.modes[m].reference_dim(), (*r)->size())};
    }
  }
  return req;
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
  for (const auto& s : p.steps) out("  r_{} = {}  (allowed: {})\n", g.modes[s.mode], g6(s.reference), g6(s.allowed));
  for (const auto& s : p.switches) out("  switch {} -> {} when {}\n", g.modes[s.from], g.modes[s.to], s.condition);
  if (!p.switches.empty()) out("guaranteed time bound: {:.6g} s\n", p.time_bound);
}

int status_code(const sg::PlanResult& res) {
  return res.status == sg::PlanStatus::Found ? kOk : res.status == sg::PlanStatus::NoPath ? kNoPlan : kBadReference;
}

/// Loads, builds and plans; prints the plan.
struct Planned {
  sg::ModeLibrary lib;
  sg::BuiltGraph built;
  sg::PlanRequest request;
  sg::PlanResult result;
};

Planned plan(const PlanArgs& a, const Out& out) {
  Planned p;
  p.lib = load(a.library);
  p.request = plan_request(p.lib, a);
  p.built = build(p.lib, a.analysis.options(p.lib));
  const sg::Planner planner(p.built.graph, reference_boxes(p.lib));
  const auto t0 = std::chrono::steady_clock::now();
  p.result = planner.plan(p.request);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  print_plan(out, p.built.graph, p.result);
  const auto& t = p.built.timings;
  out("(graph built in {:.3f} s, plan query {:.1f} us)\n", t.tubes + t.pairs + t.graph, us);
  return p;
}

int run_plan(const PlanArgs& a) {
  Outputs outputs({a.library});
  sg::OutputFile* json = outputs.add("--json", a.json);
  const Out out{outputs.any_stdout()};
  const Planned p = plan(a, out);
  Outputs::write(json, sg::plan_json(p.built.graph, p.request, p.result));
  outputs.commit();
  return status_code(p.result);
}

/// w(t) for the runs: none (w = 0), random (seeded, a point of the stage mode's current
/// disturbance piece, constant on 0.1 s intervals), or one corner of it (generator signs
/// `corner`, bit g = sign of generator g). The piece is the one at the time since the stage
/// began (the first time its field is evaluated: the stage's start).
struct DisturbanceModel {
  std::string kind;  // none | random | corner
  std::uint64_t seed = 1;
  std::uint64_t corner = 0;
  std::function<Eigen::VectorXd(std::size_t, double)> make(const sg::ModeLibrary& lib, const sg::Plan& plan) const {
    if (kind == "none") return {};
    auto start = std::make_shared<std::vector<double>>(plan.steps.size(), std::numeric_limits<double>::quiet_NaN());
    std::vector<const sr::SetpointMode*> modes;
    for (const auto& s : plan.steps) modes.push_back(&lib.modes[s.mode]);
    return [modes, start, kind = kind, seed = seed, corner = corner](std::size_t k, double t) -> Eigen::VectorXd {
      const sr::SetpointMode& m = *modes[k];
      const auto p = m.dynamics.B.cols();
      if (m.dynamics.disturbance.empty()) return Eigen::VectorXd::Zero(p);
      double& t0 = (*start)[k];
      if (std::isnan(t0) || t < t0) t0 = t;
      const double local = t - t0;
      const sr::DisturbancePiece* piece = &m.dynamics.disturbance.back();
      for (const auto& d : m.dynamics.disturbance)
        if (local < d.until) {
          piece = &d;
          break;
        }
      const Eigen::Index g = piece->set.num_generators();
      Eigen::VectorXd u(g);
      if (kind == "corner") {
        for (Eigen::Index j = 0; j < g; ++j) u(j) = (corner >> (j % 64)) & 1U ? 1.0 : -1.0;
      } else {
        const auto bucket = static_cast<std::uint64_t>(std::floor(local / 0.1));
        std::mt19937_64 rng(seed ^ (0x9E3779B97F4A7C15ULL * (k + 1)) ^ (bucket * 0xBF58476D1CE4E5B9ULL));
        std::uniform_real_distribution<double> U(-1.0, 1.0);
        for (Eigen::Index j = 0; j < g; ++j) u(j) = U(rng);
      }
      return piece->set.center() + piece->set.generators() * u;
    };
  }
};

/// The most generators of any disturbance piece of the plan's modes (the corners' sign bits).
Eigen::Index max_generators(const sg::ModeLibrary& lib, const sg::Plan& plan) {
  Eigen::Index g = 0;
  for (const auto& s : plan.steps)
    for (const auto& d : lib.modes[s.mode].dynamics.disturbance) g = std::max(g, d.set.num_generators());
  return g;
}

Eigen::VectorXd start_state(const Planned& p, const PlanArgs& a) {
  const sg::Plan& plan = *p.result.plan;
  const sr::SetpointMode& start = p.lib.modes[p.request.from];
  const Eigen::VectorXd& r = plan.steps.front().reference;
  if (a.x0.empty()) return sg::default_start_state(start, r);
  Eigen::VectorXd x0 = *as_vector(a.x0);
  if (x0.size() != start.state_dim()) throw ExitWith{kUsage, fmt::format("--x0: expected {} numbers, found {}", start.state_dim(), x0.size())};
  if (!sg::in_initial_set(start, r, x0)) {
    throw ExitWith{kBadReference, fmt::format("--x0 {} is not in S_{}({}); the guarantee starts there", g6(x0), start.name,
                                              g6(r))};
  }
  return x0;
}

std::string trajectory_csv(const sg::ModeLibrary& lib, const sg::Plan& plan, const sr::SimulationResult& run) {
  std::string csv = "t,stage,mode";
  for (const auto& s : lib.states) csv += "," + s;
  csv += "\n";
  for (std::size_t k = 0; k < run.times.size(); ++k) {
    const std::size_t st = run.stage_of_sample[k];
    csv += fmt::format("{},{},{}", run.times[k], st, lib.modes[plan.steps[st].mode].name);
    for (Eigen::Index i = 0; i < run.states[k].size(); ++i) csv += fmt::format(",{}", run.states[k](i));
    csv += "\n";
  }
  return csv;
}

int run_simulate(const PlanArgs& a) {
  Outputs outputs({a.library});
  sg::OutputFile* csv = outputs.add("--csv", a.csv);
  const Out out{outputs.any_stdout()};
  const Planned p = plan(a, out);
  if (p.result.status != sg::PlanStatus::Found) return status_code(p.result);
  const sg::Plan& plan = *p.result.plan;
  const Eigen::VectorXd x0 = start_state(p, a);
  const sr::SetpointMode& first = p.lib.modes[p.request.from];
  const Eigen::VectorXd& r0 = plan.steps.front().reference;
  out("x0 = {} ({})\n", g6(x0),
      a.x0.empty() ? fmt::format("default: S_{}({})'s blocks at 90 % of their extent along their last coordinate; the "
                                 "equilibrium is {}", first.name, g6(r0), g6(first.equilibrium(r0)))
                   : std::string("given by --x0"));
  sg::ExecuteOptions eo;
  DisturbanceModel dm{a.disturbance == "corners" ? "corner" : a.disturbance, a.seed, 0};
  const Eigen::Index gens = max_generators(p.lib, plan);
  // corners: every sign pattern of the generators (at most 2^10 of them; beyond, 1024 seeded ones).
  std::vector<std::uint64_t> patterns{0};
  if (dm.kind == "corner") {
    patterns.clear();
    if (gens <= 10) {
      for (std::uint64_t c = 0; c < (std::uint64_t{1} << gens); ++c) patterns.push_back(c);
    } else {
      std::mt19937_64 rng(a.seed);
      for (int c = 0; c < 1024; ++c) patterns.push_back(rng());
    }
  }
  dm.corner = patterns.front();
  eo.disturbance = dm.make(p.lib, plan);
  const sr::SimulationResult run0 = sg::execute_plan(p.lib, plan, x0, eo);
  out("run from x0: {} ({})\n", run0.completed ? "completed" : "FAILED", run0.message);
  for (std::size_t k = 0; k < run0.switch_times.size(); ++k) {
    out("  switch {} -> {} at t = {:.6g} s\n", p.lib.modes[plan.steps[k].mode].name, p.lib.modes[plan.steps[k + 1].mode].name,
        run0.switch_times[k]);
  }
  bool ok = run0.completed;
  if (patterns.size() > 1) {
    int good = 0;
    eo.simulation.record = false;
    for (std::uint64_t c : patterns) {
      dm.corner = c;
      eo.disturbance = dm.make(p.lib, plan);
      good += sg::execute_plan(p.lib, plan, x0, eo).completed ? 1 : 0;
    }
    out("{} of {} disturbance corners (sign patterns of W's generators) completed the plan from x0\n", good, patterns.size());
    ok = ok && good == static_cast<int>(patterns.size());
    dm.corner = patterns.front();
    eo.disturbance = dm.make(p.lib, plan);
  }
  if (a.samples > 0) {
    const sr::SetpointMode& start = p.lib.modes[p.request.from];
    std::vector<Eigen::VectorXd> xs;
    std::mt19937_64 rng(a.seed);
    for (int s = 0; s < a.samples; ++s) xs.push_back(sg::sample_initial_state(start, plan.steps.front().reference, &rng));
    std::atomic<int> good{0};
    eo.simulation.record = false;
    tbb::parallel_for(0, a.samples, [&](int s) {
      if (sg::execute_plan(p.lib, plan, xs[static_cast<std::size_t>(s)], eo).completed) ++good;
    });
    out("{} of {} random initial states completed the plan\n", good.load(), a.samples);
    ok = ok && good.load() == a.samples;
  }
  out("checked: every stage's X_i along the whole run (the last stage for {:.6g} s after its entry), switching when the "
      "supervisor's guard proves entry into the next S_j; disturbance {}\n",
      eo.simulation.final_dwell,
      dm.kind == "none" ? std::string("w = 0")
      : dm.kind == "random" ? fmt::format("random in W (seed {}, constant on 0.1 s intervals, the piece of the stage's time)", a.seed)
                            : fmt::format("at the corners of W (the first pattern for the recorded run; {} patterns)", patterns.size()));
  Outputs::write(csv, csv != nullptr ? trajectory_csv(p.lib, plan, run0) : std::string());
  outputs.commit();
  return ok ? kOk : kRunFailed;
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan", "find a mode sequence from one mode to another");
  add_plan_options(cmd, *a);
  cmd->add_option("--json", a->json, "write the plan as JSON to FILE ('-': stdout)");
  return {cmd, [a] { return run_plan(*a); }};
}

Command add_simulate_command(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "plan, then run the plan on the modes' closed-loop error dynamics (reach::simulate)");
  add_plan_options(cmd, *a);
  cmd->add_option("--x0", a->x0, "initial state, comma separated (default: S_from(r_from)'s blocks at 90 % of their extent along their last coordinate, not the equilibrium)")->delimiter(',')->check(kFinite);
  cmd->add_option("--samples", a->samples, "also run this many random initial states of S_from(r_from)")->check(CLI::Range(0, 1000000));
  cmd->add_option("--seed", a->seed, "seed of the random initial states and of the random disturbance");
  cmd->add_option("--disturbance", a->disturbance,
                  "w(t) in the runs: none (w = 0), random (seeded, within W), corners (every sign pattern of W's generators)")
      ->check(CLI::IsMember({"none", "random", "corners"}));
  cmd->add_option("--csv", a->csv, "write the trajectory from x0 (t, stage, mode, x...) to FILE ('-': stdout)");
  return {cmd, [a] { return run_simulate(*a); }};
}

}  // namespace switchyard::cli
