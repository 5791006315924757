// Explanations against closed forms: one-dimensional modes x' = -k (x - r) with interval sets,
// whose entry times and margins are known exactly (an oracle independent of the tube and the
// table's rows). Tolerances: 1e-9 where the tube is exact up to rounding (no disturbance, the
// point sets of the samples); stated per case otherwise.
#include <doctest/doctest.h>

#include <cmath>

#include "helpers.hpp"

using namespace reach_test;

namespace {

// The first multiple of `step` at which e^{-k t} eps <= d (strictly below for an open target):
// when the set r ± eps e^{-k t} lies inside an interval whose nearer end is d away from r.
double first_sample_inside(double eps, double k, double d, double step) {
  const double t = std::log(eps / d) / k;
  double s = std::ceil(t / step - 1e-9);
  if (eps * std::exp(-k * s * step) >= d) s += 1;  // strict (open target)
  return s * step;
}

}  // namespace

TEST_CASE("explanation of a consistent pair: the entry margin at t* is the closed form") {
  // x' = -(x - r), S_i(r) = r + (-1, 1), target (2, 5) open, X = (-100, 100): the tightest row
  // at t* is x <= 5 (r nearer the top), margin (5 - r) - e^{-t*}.
  const double k = 1.0, eps = 1.0;
  SetpointMode from = scalar_mode("from", k, Box(vec({-10}), vec({10})), eps, true);
  SetpointMode to = scalar_mode("to", 2.0, Box(vec({0}), vec({1})), 0, false, 2.0, 5.0);
  TubeOptions opt;
  opt.step = 0.01;
  opt.horizon = 30;
  const ModeTube tube = mode_tube(from, opt);
  for (double r : {4.2, 4.5, 2.4, 2.9}) {
    CAPTURE(r);
    const auto res = consistent_switch(from, to, vec({r}), vec({0.5}), tube);
    REQUIRE(res.verdict == Consistency::Consistent);
    const double d = std::min(r - 2.0, 5.0 - r);
    const double tstar = first_sample_inside(eps, k, d, opt.step);
    CHECK(res.entry_upper == doctest::Approx(tstar).epsilon(1e-12));
    const Explanation& e = res.explanation;
    CHECK(e.set == DecidingSet::S_to);
    CHECK(e.coordinate == 0);
    CHECK(e.time_lower == res.entry_upper);
    CHECK(e.time_upper == res.entry_upper);
    const double margin = d - eps * std::exp(-k * tstar);
    CHECK(e.margin > 0);
    CHECK(std::abs(e.margin - margin) <= 1e-9);
    CHECK(e.inequality == (r > 3.5 ? "x <= 5 (S_to)" : "x >= 2 (S_to)"));
    CHECK(e.from_ref_lower == std::vector<double>{r});
    CHECK(e.to_ref_upper == std::vector<double>{0.5});
    CHECK(e.hint == Hint::None);
  }
}

TEST_CASE("explanation of an equilibrium proof: the distance of x* = r to the target") {
  SetpointMode from = scalar_mode("from", 1.0, Box(vec({-10}), vec({10})), 1.0, true);
  SetpointMode to = scalar_mode("to", 2.0, Box(vec({0}), vec({1})), 0, false, 2.0, 5.0);
  const ModeTube tube = mode_tube(from, {});
  for (double r : {-3.0, 1.5, 5.25, 8.0}) {
    CAPTURE(r);
    const auto res = consistent_switch(from, to, vec({r}), vec({0.5}), tube);
    REQUIRE(res.verdict == Consistency::NotConsistent);
    const Explanation& e = res.explanation;
    CHECK(e.set == DecidingSet::S_to);
    CHECK(std::isinf(e.time_lower));
    CHECK(e.coordinate == 0);
    // Outside [2, 5] by the distance of r to it (the closure's row it violates most).
    const double dist = r < 2.0 ? 2.0 - r : r - 5.0;
    CHECK(std::abs(e.margin - (-dist)) <= 1e-12);
  }
}

TEST_CASE("explanation of an exit witness: x(t_1) beyond X's bound, in closed form") {
  // S_i(4.2) = [3.2, 5.2], X = (-100, 5): the states near the top start outside X, and the exit
  // witness (a state of S_i whose trajectory with w = 0 is outside X at a sample, never in S_j
  // before) shows it.
  const double step = 0.01;
  SetpointMode from = scalar_mode("from", 1.0, Box(vec({-10}), vec({10})), 1.0, true, 0, 0, Boundary::Closed, -100, 5.0);
  SetpointMode to = scalar_mode("to", 2.0, Box(vec({0}), vec({1})), 0, false, 2.0, 5.0);
  TubeOptions opt;
  opt.step = step;
  opt.horizon = 10;
  const ModeTube tube = mode_tube(from, opt);
  const auto res = consistent_switch(from, to, vec({4.2}), vec({0.5}), tube);
  REQUIRE(res.verdict == Consistency::NotConsistent);
  REQUIRE(res.witness);
  const Explanation& e = res.explanation;
  CHECK(e.set == DecidingSet::X_from);
  CHECK(e.coordinate == 0);
  CHECK(e.inequality == "x <= 5 (closure of X_from)");
  // The trajectory of the witness: x(t) = r + (x0 - r) e^{-t}; it exceeds 5 at time e.time_lower
  // by the margin's magnitude.
  const double x0 = (*res.witness)(0);
  const double x_t = 4.2 + (x0 - 4.2) * std::exp(-e.time_lower);
  CHECK(e.margin < 0);
  CHECK(std::abs(e.margin - (5.0 - x_t)) <= 1e-9);
}

TEST_CASE("explanation of a horizon cut: the closest approach, and a longer horizon decides it") {
  const double k = 1.0, eps = 1.0, r = 4.2, step = 0.01;
  SetpointMode from = scalar_mode("from", k, Box(vec({-10}), vec({10})), eps, true);
  SetpointMode to = scalar_mode("to", 2.0, Box(vec({0}), vec({1})), 0, false, 2.0, 5.0);
  TubeOptions opt;
  opt.step = step;
  opt.horizon = 30;
  const ModeTube tube = mode_tube(from, opt);
  const double tstar = first_sample_inside(eps, k, 0.8, step);  // 0.23 s
  ConsistencyOptions co;
  co.horizon = 0.1;
  const auto res = consistent_switch(from, to, vec({r}), vec({0.5}), tube, co);
  REQUIRE(res.verdict == Consistency::Unknown);
  const Explanation& e = res.explanation;
  CHECK(e.set == DecidingSet::Horizon);
  CHECK(e.hint == Hint::LongerHorizon);
  // The entry rows come closest at the last sample before the horizon: (5 - r) - e^{-t}.
  CHECK(e.time_lower == doctest::Approx(0.1).epsilon(1e-12));
  CHECK(e.margin < 0);
  CHECK(std::abs(e.margin - (0.8 - eps * std::exp(-k * e.time_lower))) <= 1e-9);
  // The hint is right: with a horizon past t* the same pair is proven.
  co.horizon = 2 * tstar;
  CHECK(consistent_switch(from, to, vec({r}), vec({0.5}), tube, co).verdict == Consistency::Consistent);
}

TEST_CASE("explanation of a target too small for the disturbance: W, with the limit margin") {
  // e' = -k e + w, |w| <= wb: the states approach r ± wb/k (the tube's limit), never inside a
  // target 0.2 from r when wb/k = 0.5; the best margin tends to 0.2 - 0.5 = -0.3 from below.
  const double k = 1.0, wb = 0.5, r = 4.8;
  SetpointMode from = scalar_mode("from", k, Box(vec({-10}), vec({10})), 1.0, true);
  from.dynamics.B = Eigen::MatrixXd::Identity(1, 1);
  from.dynamics.disturbance.push_back({std::numeric_limits<double>::infinity(), Zonotope(vec({0.0}), Eigen::MatrixXd::Constant(1, 1, wb))});
  SetpointMode to = scalar_mode("to", 2.0, Box(vec({0}), vec({1})), 0, false, 2.0, 5.0);
  TubeOptions opt;
  opt.step = 0.01;
  opt.horizon = 60;
  const ModeTube tube = mode_tube(from, opt);
  REQUIRE(tube.converged);
  const auto res = consistent_switch(from, to, vec({r}), vec({0.5}), tube);
  REQUIRE(res.verdict == Consistency::Unknown);
  const Explanation& e = res.explanation;
  CHECK(e.set == DecidingSet::W);
  CHECK(e.coordinate == 0);
  // Exact top of the reachable set at t: r + e^{-kt} + (wb/k)(1 - e^{-kt}); the tube
  // over-approximates it, so its margin is no larger than the true one.
  const double t = e.time_lower;
  const double exact = 5.0 - (r + std::exp(-k * t) + wb / k * (1 - std::exp(-k * t)));
  CHECK(e.margin <= exact + 1e-12);
  // The tube encloses the disturbance integral per step at a cost of wb δ e^{kδ} (measured:
  // 0.0263, 0.0102, 0.00505 at δ = 0.05, 0.02, 0.01; linear in δ): the stated tolerance.
  CHECK(e.margin >= exact - 1.01 * wb * opt.step * std::exp(k * opt.step));
  CHECK(exact == doctest::Approx(-0.3).epsilon(1e-6));
}

TEST_CASE("explanation of a ball cover that eats the margin: cover_loss in closed form, and a finer cover decides it") {
  // e' = -e in 2-D, S_i(r) = r + ball(0, 1), X = {d·x < 1.01} for a unit d: every trajectory keeps
  // d·e(t) <= e^{-t} <= 1 (margin 0.01 at t = 0). The tube covers the ball by a regular 16-gon
  // (8 generators) whose support exceeds the ball's by 1/cos(π/16) − 1 = 0.0196 at its vertices:
  // d at a vertex makes X unprovable, and the explanation says by how much the cover costs.
  auto mode = [](const char* name, Eigen::VectorXd d, double b) {
    SetpointMode m{.name = name,
                   .state_names = {"p", "q"},
                   .references = Box(vec({-1, -1}), vec({1, 1})),
                   .equilibrium_offset = vec({0, 0}),
                   .equilibrium_map = Eigen::MatrixXd::Identity(2, 2),
                   .tracked = {0, 1},
                   .dynamics = {-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 1), {}},
                   .initial_base = ProductSet(2),
                   .initial_shift = Eigen::MatrixXd::Identity(2, 2),
                   .constraints = ProductSet(2)};
    m.initial_base.add({0, 1}, Ball(vec({0, 0}), 1.0, Boundary::Open));
    m.constraints.add({0, 1}, HPolytope(d.transpose(), vec({b}), Boundary::Open));
    return m;
  };
  SetpointMode to = mode("to", vec({1, 0}), 100.0);
  to.initial_base = ProductSet(2);
  to.initial_base.add({0, 1}, Box(vec({-0.5, -0.5}), vec({0.5, 0.5}), Boundary::Open));
  TubeOptions opt;
  opt.step = 0.005;
  opt.horizon = 20;
  // A vertex direction of the cover: the direction of largest support of Y0 (a scan of angles).
  const ModeTube probe = mode_tube(mode("from", vec({1, 0}), 100.0), opt);
  const Zonotope y0(probe.y0_center, probe.y0_generators);
  Eigen::VectorXd d(2);
  double best = 0.0;
  for (int q = 0; q < 3600; ++q) {
    const double th = 2 * M_PI * q / 3600;
    const Eigen::VectorXd u = vec({std::cos(th), std::sin(th)});
    if (support(y0, u) > best) {
      best = support(y0, u);
      d = u;
    }
  }
  const double loss = 1.0 / std::cos(M_PI / 16) - 1.0;
  REQUIRE(best - 1.0 == doctest::Approx(loss).epsilon(1e-3));
  const SetpointMode from = mode("from", d, 1.01);
  const ModeTube tube = mode_tube(from, opt);
  const auto res = consistent_switch(from, to, vec({0, 0}), vec({0, 0}), tube);
  REQUIRE(res.verdict == Consistency::Unknown);
  const Explanation& e = res.explanation;
  CHECK(e.set == DecidingSet::X_from);
  CHECK(e.coordinate == -1);  // a facet, not one coordinate's bound
  CHECK(e.time_lower == 0.0);
  CHECK(e.hint == Hint::TighterBallCover);
  CHECK(e.cover_loss == doctest::Approx(loss).epsilon(1e-3));
  // The approximation's margin: 0.01 true, minus the cover's loss, minus the segment's enclosure.
  CHECK(e.margin < 0.01 - loss + 1e-9);
  // The hint is right: with 16 generators (loss 1/cos(π/32) − 1 = 0.0048 < 0.01; max_order 16
  // keeps Y0's order max_order / 2 = 8, so they are not reduced) the pair is proven.
  opt.ball_generators = 16;
  opt.max_order = 16;
  const ModeTube fine = mode_tube(from, opt);
  const auto fr = consistent_switch(from, to, vec({0, 0}), vec({0, 0}), fine);
  INFO(describe(fr.explanation));
  CHECK(fr.verdict == Consistency::Consistent);
}
