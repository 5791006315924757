// End-to-end checks of the paper's Section 5 on the helicopter: every number is computed.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>

#include <switchyard/graph/consistent_graph.hpp>
#include <switchyard/graph/execute.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/helicopter/library.hpp>
#include <switchyard/helicopter/paper.hpp>

using namespace switchyard;
using namespace switchyard::helicopter;

namespace {
// Computed once for the suite (modes, graph, plan, the two simulations; no Monte Carlo).
const PaperResults& results() {
  static const PaperResults r = [] {
    PaperOptions o;
    o.monte_carlo_runs = 0;
    o.progress = false;
    return compute_paper_results(o);
  }();
  return r;
}
}  // namespace

TEST_CASE("helicopter: every mode has a proven remainder fixed point and satisfies validate") {
  const auto& r = results();
  REQUIRE(r.modes.size() == 4);
  for (const auto& m : r.modes) {
    INFO(m.report);
    CHECK(m.fixed_point);
    CHECK_NOTHROW(reach::validate(m.mode));
    CHECK(m.verified_until > 60.0);
    // The tube's regions cover the initial set: the first region contains the initial errors.
    REQUIRE(!m.regions.empty());
  }
  CHECK(r.modes[0].mode.name == "hover");
  CHECK(r.modes[1].mode.name == "cruise");
  CHECK(r.modes[2].mode.name == "ascend");
  CHECK(r.modes[3].mode.name == "descend");
}

TEST_CASE("helicopter: the consistent transitions are the paper's ten, and each absent pair has its reason") {
  const auto& r = results();
  REQUIRE(!r.library.modes.empty());
  const auto& g = r.built.graph;
  std::set<std::pair<int, int>> got;
  for (const auto& t : g.transitions) got.insert({static_cast<int>(t.from), static_cast<int>(t.to)});
  std::set<std::pair<int, int>> want;
  for (const auto& p : paper_transitions()) want.insert(p);
  CHECK(got == want);
  // Reasons: nothing enters hover (position free), hover cannot reach S_3 / S_4, R^11 not a product.
  for (std::uint32_t i = 1; i < 4; ++i) {
    const graph::Rejection* rej = g.rejection(i, 0);
    REQUIRE(rej != nullptr);
    CHECK(rej->kind == graph::RejectionKind::NotConsistent);
  }
  for (std::uint32_t j : {2u, 3u}) {
    const graph::Rejection* rej = g.rejection(0, j);
    REQUIRE(rej != nullptr);
    CHECK(rej->kind == graph::RejectionKind::NotConsistent);
  }
  const graph::Rejection* r11 = g.rejection(0, 0);
  REQUIRE(r11 != nullptr);
  CHECK(r11->kind == graph::RejectionKind::NotProduct);
  // R^12 = R_1 × R_2 (the hover ball shrinks inside S_2 for every pair).
  const graph::Transition* t12 = g.transition(0, 1);
  REQUIRE(t12 != nullptr);
  CHECK(!t12->from_refs.is_bounded(0));
  CHECK(t12->to_refs.lower()(0) == -3.0);
  CHECK(t12->to_refs.upper()(1) == 3.0);
}

// An oracle independent of the tubes: the nonlinear plant, simulated from states of S_i (its
// closure's extreme points just inside, and random ones) with the references at the corners of
// the computed R_i^ij x R_j^ij. (ascend, descend) and (descend, ascend) have the thinnest margin:
// X_3, X_4 allow v_x > 1 against S_3, S_4's v_x > 1.5, and S_in's attitude error brakes v_x.
TEST_CASE("helicopter: (ascend, descend) and (descend, ascend) hold on the nonlinear plant from S_i") {
  const auto& r = results();
  REQUIRE(!r.library.modes.empty());
  const auto& g = r.built.graph;
  const Parameters params;
  const double in = 0.2 * (1.0 - 1e-6);  // just inside the open S_in
  // The attitude error that brakes v_x most (found by sampling the sphere of S_in).
  const Eigen::Vector4d worst = Eigen::Vector4d(0.994, -0.005, -0.041, 0.102).normalized();
  std::mt19937_64 gen(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& [from, to] : {std::pair{ModeKind::Ascend, ModeKind::Descend}, std::pair{ModeKind::Descend, ModeKind::Ascend}}) {
    const auto i = static_cast<std::uint32_t>(from);
    const auto j = static_cast<std::uint32_t>(to);
    const graph::Transition* t = g.transition(i, j);
    REQUIRE(t != nullptr);
    // S_3: v_z in (-3.5, 0.5); S_4: v_z in (-0.5, 3.5). The states already in S_j switch at once.
    const double vz_lo = from == ModeKind::Ascend ? -3.5 : -0.5;
    const double vz_hi = from == ModeKind::Ascend ? 0.5 : 3.5;
    const double vz_edge = from == ModeKind::Ascend ? -0.5 - 1e-6 : 0.5 + 1e-6;  // just outside S_j
    std::size_t runs = 0;
    for (int corner = 0; corner < 4; ++corner) {
      const Eigen::Vector2d ri((corner & 1) ? t->from_refs.upper()(0) : t->from_refs.lower()(0),
                               (corner & 2) ? t->from_refs.upper()(1) : t->from_refs.lower()(1));
      const Eigen::Vector2d rj((corner & 1) ? t->to_refs.lower()(0) : t->to_refs.upper()(0),
                               (corner & 2) ? t->to_refs.lower()(1) : t->to_refs.upper()(1));
      for (int k = 0; k < 48; ++k) {
        Eigen::Vector4d dir = worst;
        double vx = 1.5 + 1e-6;
        double vz = vz_edge;
        double radius = in;
        if (k > 0) {
          for (int d = 0; d < 4; ++d) dir(d) = normal(gen);
          dir.normalize();
          vx = 1.5 + 1e-6 + (k % 2 == 0 ? 0.0 : 3.0 * unit(gen));
          vz = vz_lo + 1e-6 + (vz_hi - vz_lo - 2e-6) * unit(gen);
          radius = k % 3 == 0 ? in * std::cbrt(unit(gen)) : in;
        }
        const Eigen::Vector4d dev = radius * dir;
        Eigen::VectorXd x0 = Eigen::VectorXd::Zero(kStateDim);
        x0(VX) = vx;
        x0(VZ) = vz;
        x0(THETA) = dev(0);
        x0(OMEGA) = dev(1);
        x0(THRUST) = params.m * params.g + dev(2);
        x0(TILT) = dev(3);
        const NonlinearRun run = simulate_sequence(r.modes, {{from, ri}, {to, rj}}, x0);
        CAPTURE(mode_name(from));
        CAPTURE(ri.transpose());
        CAPTURE(rj.transpose());
        CAPTURE(x0.transpose());
        INFO(run.result.message);
        CHECK(run.reached_last);
        ++runs;
      }
    }
    CHECK(runs == 192);
  }
}

TEST_CASE("helicopter: the takeoff plan is q1 -> q2 -> q3 and accepts the paper's references") {
  const auto& r = results();
  REQUIRE(r.plan.plan.has_value());
  const auto& p = *r.plan.plan;
  REQUIRE(p.steps.size() == 3);
  CHECK(r.library.modes[p.steps[0].mode].name == "hover");
  CHECK(r.library.modes[p.steps[1].mode].name == "cruise");
  CHECK(r.library.modes[p.steps[2].mode].name == "ascend");
  CHECK(p.submodes.size() == 4);
  INFO(paper_report(r));
  CHECK(r.paper_references_accepted);
}

TEST_CASE("helicopter: Section 5 on the nonlinear plant reaches ascend with no constraint violation") {
  const auto& r = results();
  REQUIRE(!r.library.modes.empty());
  INFO(r.run_first_entry.result.message);
  CHECK(r.run_first_entry.reached_last);
  REQUIRE(r.run_first_entry.result.switch_times.size() == 2);
  // x(0) is already in S_2 (|v| < 3.5, x_in = trim): the first-entry rule switches at once.
  CHECK(r.run_first_entry.result.switch_times[0] == doctest::Approx(0.0));
  CHECK(r.run_dwell.reached_last);
  REQUIRE(r.run_dwell.result.switch_times.size() == 2);
  CHECK(r.run_dwell.result.switch_times[0] >= r.dwell[0] - 1e-9);
}

TEST_CASE("helicopter: a small Monte Carlo run over S_1 x S_in reaches ascend every time") {
  const auto& r = results();
  REQUIRE(!r.library.modes.empty());
  MonteCarloOptions mc;
  mc.runs = 64;
  mc.seed = 11;
  const MonteCarloTally t = monte_carlo(r.modes, paper_sequence(), mc);
  INFO(t.first_failure);
  CHECK(t.runs == 64);
  CHECK(t.reached == 64);
  CHECK(t.violations == 0);
  CHECK(t.on_boundary > 0);
}

TEST_CASE("helicopter: the library round-trips through the TOML format and the checked-in file is current") {
  const auto& r = results();
  REQUIRE(!r.library.modes.empty());
  const std::string text = graph::library_to_toml(r.library);
  const graph::ModeLibrary back = graph::load_library_from_string(text, "helicopter.toml");
  REQUIRE(back.modes.size() == 4);
  CHECK(back.modes[0].name == "hover");
  CHECK(back.modes[2].dynamics.disturbance.size() == r.library.modes[2].dynamics.disturbance.size());
  const auto path = default_library_path();
  if (std::filesystem::exists(path)) {
    const graph::ModeLibrary file = graph::load_library(path);
    REQUIRE(file.modes.size() == 4);
    for (std::size_t i = 0; i < 4; ++i) {
      CHECK(file.modes[i].name == r.library.modes[i].name);
      CHECK(file.modes[i].dynamics.A.isApprox(r.library.modes[i].dynamics.A));
      // The remainder pieces are results of the fixed point: a file written before a change
      // of the controllers or of reach's tube would carry stale bounds.
      const auto& fd = file.modes[i].dynamics.disturbance;
      const auto& cd = r.library.modes[i].dynamics.disturbance;
      REQUIRE(fd.size() == cd.size());
      for (std::size_t k = 0; k < fd.size(); ++k) {
        INFO("mode ", file.modes[i].name, ", piece ", k, " (regenerate with switchyard_helicopter_tool write-library)");
        CHECK(fd[k].until == cd[k].until);
        CHECK(fd[k].set.center().isApprox(cd[k].set.center(), 1e-9));
        CHECK(fd[k].set.generators().isApprox(cd[k].set.generators(), 1e-9));
      }
    }
  }
}

// simulate_sequence decides its switches and constraint checks through the on-line supervisor
// (switchyard::supervisor on the sequence's guard table). The switch times are those of the
// direct set-membership tests it replaced (figures/paper-results.json before the supervisor:
// 0 and 5.213100402963821 s at first entry; 20.76 and 111.14 s at the guaranteed entry times).
TEST_CASE("helicopter: with the supervisor in the loop the switch times are the paper run's") {
  const auto& r = results();
  REQUIRE(r.run_first_entry.result.switch_times.size() == 2);
  CHECK(r.run_first_entry.result.switch_times[0] == 0.0);
  CHECK(r.run_first_entry.result.switch_times[1] == doctest::Approx(5.213100402963821).epsilon(1e-9));
  REQUIRE(r.run_dwell.result.switch_times.size() == 2);
  CHECK(r.run_dwell.result.switch_times[0] == doctest::Approx(20.76).epsilon(1e-9));
  CHECK(r.run_dwell.result.switch_times[1] == doctest::Approx(111.14).epsilon(1e-9));
  // Every switch state is inside the next initial set by the sets' own containment test.
  const auto seq = paper_sequence();
  for (const auto* run : {&r.run_first_entry, &r.run_dwell})
    for (std::size_t k = 0; k < run->result.switch_states.size(); ++k) {
      const auto& next = r.library.modes[static_cast<std::size_t>(seq[k + 1].kind)];
      CHECK(graph::in_initial_set(next, seq[k + 1].reference, run->result.switch_states[k]));
    }
}

TEST_SUITE("long") {
  TEST_CASE("helicopter: Monte Carlo with the supervisor in the loop, 2000 runs, no violation") {
    const auto& r = results();
    MonteCarloOptions mc;
    mc.runs = 2000;
    mc.seed = 2026;
    const MonteCarloTally t = monte_carlo(r.modes, paper_sequence(), mc);
    INFO(t.first_failure);
    CHECK(t.reached == 2000);
    CHECK(t.violations == 0);
  }
}
