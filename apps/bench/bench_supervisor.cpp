// The on-line supervisor's time per control step (docs/supervisor.md, "Cost per step"):
//  - supervisor_plan_step/helicopter: PlanExecutor::step on the helicopter takeoff plan (the
//    active mode's constraints X_i and the next step's guard S_{i+1}(r_{i+1})), states cycling
//    through 4096 samples around and on the guards' boundaries; a fresh executor (at step 0)
//    for each state, so each call does the full work of a step of step 0;
//  - supervisor_check_transition/synth500: check_transition on a random transition of the
//    500-mode synthetic library's graph (`switchyard synth --modes 500 --seed 1`);
//  - supervisor_permitted_transitions/synth500: every transition out of a random mode.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include <switchyard/graph.hpp>
#include <switchyard/graph/guard_export.hpp>
#include <switchyard/supervisor/supervisor.hpp>

namespace {

using namespace switchyard;
using namespace switchyard::graph;
namespace sv = switchyard::supervisor;

struct Fixture {
  ModeLibrary lib;
  std::unique_ptr<sv::Supervisor> sup;
  std::vector<Eigen::VectorXd> states;
  std::vector<std::uint32_t> picks;  // a mode or a transition per state
};

const Fixture& helicopter_plan() {
  static const Fixture f = [] {
    Fixture x;
    x.lib = load_library(std::filesystem::path(SWITCHYARD_BENCH_SOURCE_DIR) / "apps/helicopter/helicopter.toml");
    const BuiltGraph b = build_graph(x.lib);
    const Planner planner(b.graph, [&] {
      std::vector<Box> r;
      for (const auto& m : x.lib.modes) r.push_back(m.references);
      return r;
    }());
    PlanRequest req;
    req.from = static_cast<std::uint32_t>(x.lib.index_of("hover"));
    req.to = static_cast<std::uint32_t>(x.lib.index_of("ascend"));
    const PlanResult res = planner.plan(req);
    x.sup = std::make_unique<sv::Supervisor>(guard_table(x.lib.modes, *res.plan));
    std::mt19937_64 rng(1);
    const auto& step1 = x.sup->table().plan_steps[1];
    Eigen::VectorXd r1(2);
    r1 << x.sup->plan_reference(1)[0], x.sup->plan_reference(1)[1];
    for (int k = 0; k < 4096; ++k)
      x.states.push_back(sample_near_region(x.lib.modes[step1.mode], r1, x.sup->table(), x.sup->table().modes[step1.mode].initial, 1.5, rng));
    return x;
  }();
  return f;
}

const Fixture& synth500() {
  static const Fixture f = [] {
    Fixture x;
    x.lib = synthetic_library(500, 1);
    const BuiltGraph b = build_graph(x.lib);
    x.sup = std::make_unique<sv::Supervisor>(guard_table(x.lib.modes, b.graph));
    std::mt19937_64 rng(2);
    const auto& t = x.sup->table();
    for (int k = 0; k < 4096; ++k) {
      const auto tr = std::uniform_int_distribution<std::uint32_t>(0, static_cast<std::uint32_t>(t.transitions.size() - 1))(rng);
      const auto& g = t.transitions[tr];
      const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(t.ref_values.data() + g.default_to_ref, t.modes[g.to].ref_dim);
      x.states.push_back(sample_near_region(x.lib.modes[g.to], r, t, t.modes[g.to].initial, 1.5, rng));
      x.picks.push_back(tr);
    }
    return x;
  }();
  return f;
}

void supervisor_plan_step_helicopter(benchmark::State& state) {
  const Fixture& f = helicopter_plan();
  std::size_t k = 0, switched = 0;
  const std::size_t n = f.sup->state_dim();
  for (auto _ : state) {
    const Eigen::VectorXd& x = f.states[k++ & 4095];
    sv::PlanExecutor ex(*f.sup, sv::SwitchRule::FirstEntry);  // at step 0: three stores, no allocation
    const sv::PlanStepReport rep = ex.step(1.0, {x.data(), n});
    switched += rep.switched;
    benchmark::DoNotOptimize(rep);
  }
  state.counters["rows_per_step"] = static_cast<double>(f.sup->table().rows.size());
  state.counters["switched_fraction"] = static_cast<double>(switched) / static_cast<double>(state.iterations());
}
BENCHMARK(supervisor_plan_step_helicopter)->Unit(benchmark::kNanosecond);

void supervisor_check_plan_switch_helicopter(benchmark::State& state) {
  const Fixture& f = helicopter_plan();
  std::size_t k = 0;
  const std::size_t n = f.sup->state_dim();
  for (auto _ : state) {
    const Eigen::VectorXd& x = f.states[k++ & 4095];
    benchmark::DoNotOptimize(f.sup->check_plan_switch(0, sv::SwitchRule::FirstEntry, 1.0, {x.data(), n}));
  }
}
BENCHMARK(supervisor_check_plan_switch_helicopter)->Unit(benchmark::kNanosecond);

void supervisor_check_transition_synth500(benchmark::State& state) {
  const Fixture& f = synth500();
  const auto& t = f.sup->table();
  std::size_t k = 0;
  const std::size_t n = f.sup->state_dim();
  for (auto _ : state) {
    const std::size_t i = k++ & 4095;
    const auto& g = t.transitions[f.picks[i]];
    const Eigen::VectorXd& x = f.states[i];
    const std::span<const double> rt(t.ref_values.data() + g.default_to_ref, t.modes[g.to].ref_dim);
    // The source reference: the lower corner of R_i^ij (inside it: closed boxes in synth).
    const std::span<const double> rs(t.box_lower.data() + t.boxes[g.from_refs].begin, t.boxes[g.from_refs].dim);
    benchmark::DoNotOptimize(f.sup->check_transition(f.picks[i], rs, rt, {x.data(), n}));
  }
  state.counters["transitions"] = static_cast<double>(t.transitions.size());
}
BENCHMARK(supervisor_check_transition_synth500)->Unit(benchmark::kNanosecond);

void supervisor_permitted_transitions_synth500(benchmark::State& state) {
  const Fixture& f = synth500();
  const auto& t = f.sup->table();
  std::vector<std::uint32_t> out(t.transitions.size());
  std::size_t k = 0, permitted = 0;
  const std::size_t n = f.sup->state_dim();
  for (auto _ : state) {
    const std::size_t i = k++ & 4095;
    const auto& g = t.transitions[f.picks[i]];
    const std::span<const double> rs(t.box_lower.data() + t.boxes[g.from_refs].begin, t.boxes[g.from_refs].dim);
    const Eigen::VectorXd& x = f.states[i];
    permitted += f.sup->permitted_transitions(g.from, rs, {x.data(), n}, out);
  }
  state.counters["out_degree"] = static_cast<double>(t.transitions.size()) / static_cast<double>(t.modes.size());
  state.counters["permitted_per_call"] = static_cast<double>(permitted) / static_cast<double>(state.iterations());
}
BENCHMARK(supervisor_permitted_transitions_synth500)->Unit(benchmark::kNanosecond);

}  // namespace
