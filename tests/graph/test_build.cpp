// build_graph end to end (reach's tubes and analyse_pair, then Algorithm 1), and every plan
// found is executed by reach::simulate from sampled initial states (Proposition 1 in practice).

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>
#include <string>

#include <switchyard/graph.hpp>

using namespace switchyard;
using namespace switchyard::graph;

namespace {

const std::filesystem::path source_dir = SWITCHYARD_SOURCE_DIR;

std::vector<Box> refs_of(const ModeLibrary& lib) {
  std::vector<Box> r;
  for (const auto& m : lib.modes) r.push_back(m.references);
  return r;
}

/// Runs the plan from `samples` random initial states of S_start(r_start), with a random
/// constant disturbance inside the mode's last (tightest) disturbance piece in each stage.
/// Every run must switch through every planned mode and finish without a constraint violation.
void execute_from_samples(const ModeLibrary& lib, const Plan& plan, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto& start = lib.modes[plan.steps.front().mode];
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd x0 = sample_initial_state(start, plan.steps.front().reference, &rng);
    REQUIRE(in_initial_set(start, plan.steps.front().reference, x0));
    std::vector<Eigen::VectorXd> w;
    for (const auto& step : plan.steps) {
      const auto& d = lib.modes[step.mode].dynamics;
      if (d.disturbance.empty()) {
        w.push_back(Eigen::VectorXd::Zero(d.B.cols()));
        continue;
      }
      const Zonotope& z = d.disturbance.back().set;
      Eigen::VectorXd xi(z.num_generators());
      for (Eigen::Index i = 0; i < xi.size(); ++i) xi(i) = u(rng);
      w.push_back(z.center() + z.generators() * xi);
    }
    ExecuteOptions o;
    o.simulation.record = false;
    o.simulation.final_dwell = 1.0;
    o.disturbance = [w](std::size_t k, double) { return w[k]; };
    const reach::SimulationResult r = execute_plan(lib, plan, x0, o);
    CAPTURE(s);
    CAPTURE(format_vector(x0));
    CAPTURE(r.message);
    CHECK(r.completed);
    CHECK_FALSE(r.violation.has_value());
    REQUIRE(r.switch_times.size() == plan.switches.size());
    for (std::size_t k = 0; k < plan.switches.size(); ++k) {
      // The switch state is in the next initial set, no later than the guaranteed bound (from the stage start).
      CHECK(in_initial_set(lib.modes[plan.steps[k + 1].mode], plan.steps[k + 1].reference, r.switch_states[k]));
      const double start_k = k == 0 ? 0.0 : r.switch_times[k - 1];
      CHECK(r.switch_times[k] - start_k <= plan.switches[k].entry_upper + 1e-6);
    }
  }
}

}  // namespace

TEST_CASE("the example library gives the expected consistent graph") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  const BuiltGraph b = build_graph(lib);
  const ConsistentGraph& g = b.graph;
  std::set<std::pair<std::string, std::string>> edges;
  for (const auto& t : g.transitions) {
    edges.insert({g.modes[t.from], g.modes[t.to]});
    CHECK(t.origin == Origin::Paper);
    CHECK(t.entry_lower <= t.entry_upper);
  }
  const std::set<std::pair<std::string, std::string>> expected{
      {"hold", "cruise"}, {"cruise", "cruise"}, {"cruise", "fast"}, {"fast", "cruise"}, {"fast", "fast"}};
  CHECK(edges == expected);
  // hold -> cruise: R^ij = R_hold x R_cruise (the hold ball shrinks to v = 0, inside S_cruise for every r).
  const Transition* hc = g.transition(0, 1);
  REQUIRE(hc != nullptr);
  CHECK(std::isinf(hc->from_refs.lower()(0)));
  CHECK(hc->to_refs.lower()(0) == -3.0);
  CHECK(hc->to_refs.upper()(0) == 3.0);
  // The rejected pairs and why.
  CHECK(g.rejection(0, 0)->kind == RejectionKind::NotProduct);  // hold -> hold: |r - r'| small
  CHECK(g.rejection(0, 2)->kind == RejectionKind::NotConsistent);
  CHECK(g.rejection(1, 0)->kind == RejectionKind::NotConsistent);  // into hold: position free
  CHECK(g.rejection(2, 0)->kind == RejectionKind::NotConsistent);
  CHECK(g.rejected.size() == 4);
  // hold can only be left: no transition enters it.
  CHECK(g.in_offsets[1] - g.in_offsets[0] == 0);
  CHECK(b.pairs.size() == 9);
}

TEST_CASE("plans on the example library are executed by reach::simulate") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  const BuiltGraph b = build_graph(lib);
  const Planner planner(b.graph, refs_of(lib));
  for (Cost cost : {Cost::Switches, Cost::Time}) {
    for (double r0 : {-5.0, 0.0, 12.0}) {
      const PlanResult r = planner.plan({0, 2, Eigen::VectorXd::Constant(1, r0), std::nullopt, cost});
      REQUIRE(r.status == PlanStatus::Found);
      CHECK(r.plan->steps.size() == 3);  // hold -> cruise -> fast
      CHECK(r.plan->steps[0].reference(0) == r0);
      CHECK(box_contains(r.plan->steps[1].allowed, r.plan->steps[1].reference));
      execute_from_samples(lib, *r.plan, 40, 7);
    }
  }
  // A start reference that needs the self-transition cruise -> cruise to change the setpoint.
  const PlanResult r = planner.plan({1, 2, Eigen::VectorXd::Constant(1, -2.5), Eigen::VectorXd::Constant(1, 3.5), Cost::Switches});
  REQUIRE(r.status == PlanStatus::Found);
  CHECK(r.plan->switches.size() == 2);
  execute_from_samples(lib, *r.plan, 40, 8);
  // Unreachable target: nothing enters hold.
  const PlanResult none = planner.plan({2, 0, std::nullopt, std::nullopt, Cost::Switches});
  CHECK(none.status == PlanStatus::NoPath);
  CHECK(none.blocking.size() == 2);  // (cruise, hold) and (fast, hold)
}

namespace {
void synthetic_plans(std::size_t modes, std::uint64_t seed, const SynthOptions& family = {}) {
  const ModeLibrary lib = synthetic_library(modes, seed, family);
  const BuiltGraph b = build_graph(lib);
  const double density = b.graph.edge_density();
  CHECK(density > 0.0);
  CHECK(density < 1.0);
  const Planner planner(b.graph, refs_of(lib));
  std::mt19937_64 rng(3);
  int found = 0;
  for (int q = 0; q < 40; ++q) {
    const auto from = static_cast<std::uint32_t>(rng() % lib.modes.size());
    const auto to = static_cast<std::uint32_t>(rng() % lib.modes.size());
    const PlanResult r = planner.plan({from, to, std::nullopt, std::nullopt, q % 2 ? Cost::Time : Cost::Switches});
    if (r.status != PlanStatus::Found) {
      CHECK(r.status == PlanStatus::NoPath);
      CHECK_FALSE(r.message.empty());
      continue;
    }
    ++found;
    execute_from_samples(lib, *r.plan, 5, static_cast<std::uint64_t>(q));
  }
  CHECK(found > 0);
}
}  // namespace

TEST_CASE("synthetic library: neither empty nor complete, and its plans execute") { synthetic_plans(6, 5); }

TEST_CASE("synthetic library variants: their shape, and their plans execute") {
  for (int channels : {1, 3, 4}) {
    CAPTURE(channels);
    const ModeLibrary lib = synthetic_library(5, 2, SynthOptions{channels, true, 0.01});
    CHECK(lib.states.size() == static_cast<std::size_t>(2 * channels + 1));
    for (const auto& m : lib.modes) CHECK(m.reference_dim() == channels + 1);
    synthetic_plans(6, 5, SynthOptions{channels, true, 0.01});
  }
  synthetic_plans(6, 5, SynthOptions{2, false, 0.01});
  synthetic_plans(6, 5, SynthOptions{2, true, 0.05});
  // The default family is the published one: options equal to the defaults change nothing.
  CHECK(library_to_toml(synthetic_library(7, 3, SynthOptions{2, true, 0.01})) == library_to_toml(synthetic_library(7, 3)));
  CHECK_THROWS_AS(synthetic_library(5, 1, SynthOptions{0, true, 0.01}), std::invalid_argument);
  CHECK_THROWS_AS(synthetic_library(5, 1, SynthOptions{5, true, 0.01}), std::invalid_argument);
  CHECK_THROWS_AS(synthetic_library(5, 1, SynthOptions{2, true, -1.0}), std::invalid_argument);
  CHECK_THROWS_AS(synthetic_library(5, 1, SynthOptions{2, true, std::nan("")}), std::invalid_argument);
}

TEST_SUITE("long") {
  TEST_CASE("synthetic library of 24 modes: plans execute") { synthetic_plans(24, 5); }
}
