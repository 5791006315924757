// The car example (docs/modelling.md, "A worked example: a car"): the checked-in library against
// a rebuild from the plant, the remainder bounds against sampling of the true remainder, the
// regions against simulation of the true closed loop, and the plan against a Monte Carlo on the
// nonlinear plant (300 runs here, 10^4 in the suite "long").

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include <switchyard/car/modes.hpp>
#include <switchyard/car/monte_carlo.hpp>

namespace {

using namespace switchyard;
namespace car = switchyard::car;

graph::ModeLibrary checked_in() { return graph::load_library(car::default_library_path()); }

// The plan of docs/modelling.md: overtake at town speed and return to the right lane fast.
car::PlannedRun overtaking_plan(const graph::ModeLibrary& lib) {
  return car::plan_between(lib, "right", "fast_right", Eigen::Vector2d(13.0, 0.0));
}

void check_tally(const car::MonteCarloTally& t, std::size_t runs) {
  MESSAGE(car::describe(t));
  CHECK(t.runs == runs);
  CHECK(t.violations == 0);
  CHECK(t.stuck == 0);
  CHECK(t.reached == runs);
  CHECK(t.on_boundary > runs / 10);  // the faces of S are sampled
  CHECK((t.min_margin.array() > 0.0).all());
}

}  // namespace

TEST_CASE("car: the plan right -> left -> medium -> fast -> fast_right holds on the nonlinear car (300 Monte Carlo runs)") {
  const graph::ModeLibrary lib = checked_in();
  const car::PlannedRun plan = overtaking_plan(lib);
  MESSAGE(car::describe(plan, lib));
  CHECK(plan.modes == std::vector<std::string>{"right", "left", "medium", "fast", "fast_right"});
  CHECK(plan.references.front() == Eigen::Vector2d(13.0, 0.0));
  car::MonteCarloOptions o;
  o.runs = 300;
  check_tally(car::monte_carlo(lib, plan, o), o.runs);
}

TEST_CASE("car: a plan that leaves X is caught by the Monte Carlo (the check can fail)") {
  // The same plan with a disturbance ten times the modes' bound on y: the runs drift out of the
  // lane tolerance the modes were proven for; the Monte Carlo must see violations or stuck runs.
  const graph::ModeLibrary lib = checked_in();
  const car::PlannedRun plan = overtaking_plan(lib);
  car::MonteCarloOptions o;
  o.runs = 100;
  o.disturbance.lateral = 2.0;
  o.corner_fraction = 1.0;
  const car::MonteCarloTally t = car::monte_carlo(lib, plan, o);
  MESSAGE(car::describe(t));
  CHECK(t.reached < t.runs);
}

TEST_SUITE("long") {
TEST_CASE("car: the plan holds on the nonlinear car in 10^4 Monte Carlo runs") {
  const graph::ModeLibrary lib = checked_in();
  const car::PlannedRun plan = overtaking_plan(lib);
  car::MonteCarloOptions o;
  o.runs = 10000;
  check_tally(car::monte_carlo(lib, plan, o), o.runs);
}

TEST_CASE("car: the modes rebuilt from the plant are the checked-in library; sampled remainders and simulated errors stay in the bounds") {
  const std::vector<car::CarMode> modes = car::build_modes();
  const graph::ModeLibrary lib = car::car_library(modes);
  CHECK(graph::library_to_toml(lib) == graph::library_to_toml(checked_in()));
  const car::Plant f{};
  for (const car::CarMode& m : modes) {
    const auto& rb = m.regulator.remainder;
    REQUIRE(rb.proven);
    const Eigen::MatrixXd A = m.regulator.mode.dynamics.A;
    const Box& R = m.regulator.mode.references;
    std::mt19937_64 rng(19);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    // 1. The true remainder g(e, r) = F_T(x*(r) + e, r) - A e at samples of Ω_q × R_i.
    std::string tight;
    for (std::size_t q = 0; q < rb.regions.size(); ++q) {
      const IntervalVector& om = rb.regions[q];
      const IntervalVector& w = rb.remainders[q];
      Eigen::Vector3d worst = Eigen::Vector3d::Zero();
      for (int s = 0; s < 4000; ++s) {
        auto pick = [&](const Interval& x) {
          const double t = s % 4 == 0 ? (U(rng) < 0.5 ? 0.0 : 1.0) : U(rng);  // a quarter on the faces
          return x.lower() + t * (x.upper() - x.lower());
        };
        const Eigen::Vector3d e(pick(om(0)), pick(om(1)), pick(om(2)));
        const std::array<double, 2> r{R.lower()(0) + U(rng) * (R.upper()(0) - R.lower()(0)),
                                      R.lower()(1) + U(rng) * (R.upper()(1) - R.lower()(1))};
        const std::array<double, 4> x{100.0 * U(rng), r[0] + e(0), r[1] + e(1), e(2)};
        const auto F = f(x, m.controller(x, r));
        const Eigen::Vector3d g = Eigen::Vector3d(F[1], F[2], F[3]) - A * e;
        for (std::size_t a = 0; a < rb.rows.size(); ++a) {
          const auto row = rb.rows[a];
          const Interval& b = w(static_cast<Eigen::Index>(a));
          CHECK(g(row) >= b.lower() - 1e-12);
          CHECK(g(row) <= b.upper() + 1e-12);
          const double bound = std::max(std::abs(b.lower()), std::abs(b.upper()));
          if (bound > 0) worst(row) = std::max(worst(row), std::abs(g(row)) / bound);
        }
      }
      tight += fmt::format(" [{:.2f} {:.2f} {:.2f}]", worst(0), worst(1), worst(2));
      CHECK(worst.maxCoeff() > 0.05);  // not vacuous
    }
    MESSAGE(m.spec.name << ": sampled |g| / bound per piece (rows v, y, psi):" << tight);
    // 2. True closed loops from S_i(r) under corner disturbances stay in the regions Ω_q.
    car::PlannedRun one;
    one.modes = {m.spec.name};
    car::MonteCarloOptions o;
    o.final_dwell = rb.verified_until;
    for (int run = 0; run < 40; ++run) {
      const Eigen::Vector2d r(R.lower()(0) + U(rng) * (R.upper()(0) - R.lower()(0)), R.lower()(1) + U(rng) * (R.upper()(1) - R.lower()(1)));
      one.references = {r};
      Eigen::Vector4d x0(0.0, 0, 0, 0);
      for (int c = 0; c < 3; ++c) {
        const double lo = m.spec.initial_lower(c), hi = m.spec.initial_upper(c);
        const double t = run % 2 == 0 ? (U(rng) < 0.5 ? 1e-9 : 1.0 - 1e-9) : U(rng);  // half at corners of S
        x0(c + 1) = lo + t * (hi - lo);
      }
      x0(2) += r(1);
      const Eigen::Vector2d wv((run / 2) % 2 ? 0.1 : -0.1, (run / 4) % 2 ? 0.05 : -0.05);
      const reach::SimulationResult sim = car::simulate_plan(one, x0, wv, o);
      REQUIRE(!sim.violation);
      std::size_t q = 0;
      for (std::size_t i = 0; i < sim.times.size(); ++i) {
        while (sim.times[i] >= rb.piece_ends[q]) ++q;
        const Eigen::VectorXd& x = sim.states[i];
        const Eigen::Vector3d e(x(1) - r(0), x(2) - r(1), x(3));
        for (int c = 0; c < 3; ++c) {
          CHECK(e(c) > rb.regions[q](c).lower());
          CHECK(e(c) < rb.regions[q](c).upper());
        }
      }
    }
  }
}
}
