// Verdicts that do not go through the tube's outer set: "already inside at t = 0" and the
// exit witness (a state that leaves X_i before it can enter S_j). Each is checked against an
// independent oracle: sampling of the initial set, and a hand-written RK4 integration.
#include <doctest/doctest.h>

#include <random>

#include "helpers.hpp"

using namespace reach_test;

namespace {

// Two tracked states, r = target of x1: x' = A (x − [r, 0]), x2 decays fast and kicks x1 by
// `kick` x2. Fixed initial set x1 ∈ (s0, s1), x2 ∈ (−1, 1) (open), X: x1 > xlo (open).
SetpointMode kicked_mode(const char* name, double kick, Box refs, double s0, double s1, double xlo) {
  Eigen::MatrixXd A(2, 2);
  A << -1.0, kick, 0.0, -10.0;
  SetpointMode m{.name = name,
                 .state_names = {"x1", "x2"},
                 .references = std::move(refs),
                 .equilibrium_offset = Eigen::VectorXd::Zero(2),
                 .equilibrium_map = (Eigen::MatrixXd(2, 1) << 1.0, 0.0).finished(),
                 .tracked = {0, 1},
                 .dynamics = {A, Eigen::MatrixXd::Zero(2, 1), {}},
                 .initial_base = ProductSet(2),
                 .initial_shift = Eigen::MatrixXd::Zero(2, 1),
                 .constraints = ProductSet(2)};
  m.initial_base.add({0, 1}, Box(vec({s0, -1.0}), vec({s1, 1.0}), Boundary::Open));
  m.constraints.add({0}, Box(vec({xlo}), vec({100.0}), Boundary::Open));
  return m;
}

// RK4 of x' = A (x − x*) with a small fixed step: the first time x1 <= bound, and the largest
// x1 seen before it (or nullopt if x1 never drops to bound within t_end).
struct Drop {
  double time = -1.0;
  double max_before = -1e300;
};
Drop first_drop(const SetpointMode& m, const Eigen::VectorXd& r, Eigen::VectorXd x, double bound, double t_end) {
  const Eigen::MatrixXd& A = m.dynamics.A;
  const Eigen::VectorXd xs = m.equilibrium(r);
  auto f = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd { return A * (y - xs); };
  const double h = 1e-4;
  Drop d;
  for (double t = 0.0; t < t_end; t += h) {
    if (x(0) <= bound) {
      d.time = t;
      return d;
    }
    d.max_before = std::max(d.max_before, x(0));
    const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return d;
}

}  // namespace

TEST_CASE("fixed initial set inside the target: consistent at t* = 0; sampling agrees") {
  // S_i = (1, 2) ⊆ S_j = (0, 3), both fixed; X_i = (−100, 100).
  const auto from = scalar_mode("a", 1.0, Box(vec({-1}), vec({1})), 0, false, 1.0, 2.0);
  const auto to = scalar_mode("b", 1.0, Box(vec({-1}), vec({1})), 0, false, 0.0, 3.0);
  const auto tube = mode_tube(from);
  const auto pa = analyse_pair(from, to, tube);
  CAPTURE(pa.reason);
  CHECK(pa.verdict == Consistency::Consistent);
  CHECK(pa.shape == ProductShape::Product);
  CHECK(pa.entry_upper == 0.0);
  std::mt19937_64 rng(7);
  for (int s = 0; s < 2000; ++s) {
    const Eigen::VectorXd x = sample_initial(from, vec({0.0}), rng);
    if (in_initial(from, vec({0.0}), x)) CHECK(in_initial(to, vec({0.0}), x));
  }
  // The same set is inside itself, open boundaries included.
  CHECK(analyse_pair(from, from, tube).entry_upper == 0.0);
  // Not inside: S_i = (1, 4) reaches past 3; the verdict must not come from t = 0.
  const auto wide = scalar_mode("w", 1.0, Box(vec({-1}), vec({1})), 0, false, 1.0, 4.0);
  const auto wide_tube = mode_tube(wide);
  const auto pw = analyse_pair(wide, to, wide_tube);
  CAPTURE(pw.reason);
  CHECK(pw.reason.find("entered at t* = 0") == std::string::npos);
  // A closed S_i = [1, 3] is not inside the open (0, 3): the point 3 is not.
  const auto closed = scalar_mode("c", 1.0, Box(vec({-1}), vec({1})), 0, false, 1.0, 3.0, Boundary::Closed);
  const auto closed_tube = mode_tube(closed);
  CHECK(analyse_pair(closed, to, closed_tube).reason.find("entered at t* = 0") == std::string::npos);
  CHECK_FALSE(in_initial(to, vec({0.0}), vec({3.0})));
}

TEST_CASE("a ball inside the same ball is inside at t = 0, a larger one is not") {
  auto ball_mode = [](const char* name, double radius) {
    SetpointMode m{.name = name,
                   .state_names = {"x", "y"},
                   .references = Box(vec({0.0}), vec({1.0})),
                   .equilibrium_offset = Eigen::VectorXd::Zero(2),
                   .equilibrium_map = (Eigen::MatrixXd(2, 1) << 1.0, 0.0).finished(),
                   .tracked = {0, 1},
                   .dynamics = {-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 1), {}},
                   .initial_base = ProductSet(2),
                   .initial_shift = Eigen::MatrixXd::Zero(2, 1),
                   .constraints = ProductSet(2)};
    m.initial_base.add({0, 1}, Ball(vec({0.0, 0.0}), radius, Boundary::Open));
    return m;
  };
  const auto small = ball_mode("small", 0.2), big = ball_mode("big", 0.25);
  const auto small_tube = mode_tube(small), big_tube = mode_tube(big);
  CHECK(analyse_pair(small, small, small_tube).entry_upper == 0.0);
  CHECK(analyse_pair(small, big, small_tube).entry_upper == 0.0);
  const auto pa = analyse_pair(big, small, big_tube);
  CAPTURE(pa.reason);
  CHECK(pa.reason.find("entered at t* = 0") == std::string::npos);
  CHECK_FALSE(in_initial(small, vec({0.0}), vec({0.0, 0.22})));  // a point of big outside small
}

TEST_CASE("exit witness: a state that dips out of X_i before reaching S_j; RK4 confirms it") {
  // x1 starts in (1, 2); x2 = −1 kicks it down by about kick / 13 before x2 has decayed.
  // X: x1 > 0.5. Target: x1 ∈ (2.5, 3.5) (and x2 ∈ (−1, 1)), r ∈ [2.8, 3.2].
  const auto from = kicked_mode("kicked", 20.0, Box(vec({2.8}), vec({3.2})), 1.0, 2.0, 0.5);
  const auto to = kicked_mode("target", 10.0, Box(vec({2.8}), vec({3.2})), 2.5, 3.5, -100.0);
  const auto tube = mode_tube(from);
  const auto pa = analyse_pair(from, to, tube);
  CAPTURE(pa.reason);
  CHECK(pa.verdict == Consistency::NotConsistent);
  CHECK(pa.shape == ProductShape::Empty);
  REQUIRE(pa.witness.has_value());
  const Eigen::VectorXd x0 = *pa.witness;
  for (double r : {2.8, 3.0, 3.2}) {
    CAPTURE(r);
    CHECK(in_initial(from, vec({r}), x0));
    const Drop d = first_drop(from, vec({r}), x0, 0.5, 5.0);
    CHECK(d.time > 0.0);           // leaves X = {x1 > 0.5}
    CHECK(d.max_before <= 2.5);    // without having entered the target on the way
    // The per-point decision agrees.
    const auto c = consistent_switch(from, to, vec({r}), vec({3.0}), tube);
    CAPTURE(c.reason);
    CHECK(c.verdict == Consistency::NotConsistent);
  }
  // A weak kick does not leave X: no witness, and indeed RK4 sees no exit from the worst state.
  const auto gentle = kicked_mode("gentle", 3.0, Box(vec({2.8}), vec({3.2})), 1.0, 2.0, 0.5);
  const auto gentle_tube = mode_tube(gentle);
  const auto pg = analyse_pair(gentle, to, gentle_tube);
  CAPTURE(pg.reason);
  CHECK(pg.verdict != Consistency::NotConsistent);
  CHECK(first_drop(gentle, vec({2.8}), vec({1.0 + 1e-9, -1.0 + 1e-9}), 0.5, 5.0).time < 0.0);
}
