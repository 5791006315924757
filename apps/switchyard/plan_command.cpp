// switchyard plan and switchyard simulate: a mode sequence from one mode to another, and its
// run on the modes' closed-loop error dynamics.

#include <atomic>
#include <chrono>
#include <random>
#include <tuple>

#include <tbb/parallel_for.h>

#include "cli.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;

namespace {

struct PlanArgs {
  std::string library, from, to, cost = "switches";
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
  for (const auto& s : p.steps) out("  r_{} = {}  (allowed: {})\n", g.modes[s.mode], sg::format_vector(s.reference), sg::format_box(s.allowed));
  for (const auto& s : p.switches) out("  switch {} -> {} when {}\n", g.modes[s.from], g.modes[s.to], s.condition);
  if (!p.switches.empty()) out("guaranteed time bound: {:.4g} s\n", p.time_bound);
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

Eigen::VectorXd start_state(const Planned& p, const PlanArgs& a) {
  const sg::Plan& plan = *p.result.plan;
  const sr::SetpointMode& start = p.lib.modes[p.request.from];
  const Eigen::VectorXd& r = plan.steps.front().reference;
  if (a.x0.empty()) return sg::sample_initial_state(start, r, nullptr);
  Eigen::VectorXd x0 = *as_vector(a.x0);
  if (x0.size() != start.state_dim()) throw ExitWith{kUsage, fmt::format("--x0: expected {} numbers, found {}", start.state_dim(), x0.size())};
  if (!sg::in_initial_set(start, r, x0)) {
    throw ExitWith{kBadReference, fmt::format("--x0 {} is not in S_{}({}); the guarantee starts there", sg::format_vector(x0), start.name,
                                              sg::format_vector(r))};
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
  sg::ExecuteOptions eo;
  const sr::SimulationResult run0 = sg::execute_plan(p.lib, plan, x0, eo);
  out("run from x0 = {}: {} ({})\n", sg::format_vector(x0), run0.completed ? "completed" : "FAILED", run0.message);
  for (std::size_t k = 0; k < run0.switch_times.size(); ++k) {
    out("  switch {} -> {} at t = {:.4f} s\n", p.lib.modes[plan.steps[k].mode].name, p.lib.modes[plan.steps[k + 1].mode].name,
        run0.switch_times[k]);
  }
  bool ok = run0.completed;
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
  cmd->add_option("--x0", a->x0, "initial state, comma separated (default: the centre of S_from(r_from))")->delimiter(',')->check(kFinite);
  cmd->add_option("--samples", a->samples, "also run this many random initial states of S_from(r_from)")->check(CLI::Range(0, 1000000));
  cmd->add_option("--seed", a->seed, "seed of the random initial states");
  cmd->add_option("--csv", a->csv, "write the trajectory from x0 (t, stage, mode, x...) to FILE ('-': stdout)");
  return {cmd, [a] { return run_simulate(*a); }};
}

}  // namespace switchyard::cli
