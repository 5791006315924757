// X_i kept by an invariant box (reach/src/box_invariance.cpp) against closed forms: diagonal
// modes whose S_i touches a closed X_i (kept), a rotating mode whose states leave X_i (the
// closed-form trajectory leaves it: the argument must not hold), disturbances, open sets.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "../../reach/src/box_invariance.hpp"
#include "helpers.hpp"

using namespace reach_test;
using switchyard::reach::detail::x_kept_by_invariant_box;

namespace {
SetpointMode planar(const Eigen::Matrix2d& A, Box S, Box X, bool moving) {
  SetpointMode m{.name = "m",
                 .state_names = {"x", "y"},
                 .references = Box(vec({0.25, 0.25}), vec({0.75, 0.75})),
                 .equilibrium_offset = Eigen::VectorXd::Zero(2),
                 .equilibrium_map = Eigen::MatrixXd::Identity(2, 2),
                 .tracked = {0, 1},
                 .dynamics = {A, Eigen::MatrixXd::Zero(2, 1), {}},
                 .initial_base = ProductSet(2),
                 .initial_shift = moving ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(2, 2)) : Eigen::MatrixXd(Eigen::MatrixXd::Zero(2, 2)),
                 .constraints = ProductSet(2)};
  m.initial_base.add({0, 1}, S);
  m.constraints.add({0, 1}, X);
  return m;
}
const Box kUnit(vec({0, 0}), vec({1, 1}));
}  // namespace

TEST_CASE("invariant box: a fixed S_i touching a closed X_i under diagonal contraction is kept") {
  Eigen::Matrix2d A;
  A << -1, 0, 0, -3;
  const auto m = planar(A, kUnit, Box(vec({0, 0}), vec({1, 2})), false);
  CHECK(x_kept_by_invariant_box(m, m.references.lower(), m.references.upper()));
  // References outside X_i: x* leaves it, so do the trajectories (x → x*).
  CHECK(!x_kept_by_invariant_box(m, vec({0.5, 0.5}), vec({1.5, 0.75})));
  // An open X_i touched by the closed S_i: S_i is not inside X_i.
  const auto open_x = planar(A, kUnit, Box(vec({0, 0}), vec({1, 2}), Boundary::Open), false);
  CHECK(!x_kept_by_invariant_box(open_x, open_x.references.lower(), open_x.references.upper()));
  // An open S_i touching an open X_i: its states are inside, and stay in the open hull.
  const auto open_both = planar(A, Box(vec({0, 0}), vec({1, 1}), Boundary::Open), Box(vec({0, 0}), vec({1, 2}), Boundary::Open), false);
  CHECK(x_kept_by_invariant_box(open_both, open_both.references.lower(), open_both.references.upper()));
  // Moving S_i(r) = r + [-0.25, 0.25]^2 touching X_i = [0, 1]^2 at the references' corners.
  const auto moving = planar(A, Box(vec({-0.25, -0.25}), vec({0.25, 0.25})), kUnit, true);
  CHECK(x_kept_by_invariant_box(moving, moving.references.lower(), moving.references.upper()));
  CHECK(!x_kept_by_invariant_box(moving, vec({0.25, 0.25}), vec({0.76, 0.75})));
}

TEST_CASE("invariant box: a disturbance that pushes out of the face is not kept, one that cannot is") {
  Eigen::Matrix2d A;
  A << -1, 0, 0, -1;
  auto m = planar(A, kUnit, Box(vec({0, 0}), vec({1, 1})), false);
  m.dynamics.B = Eigen::MatrixXd::Identity(2, 2);
  auto with_w = [&](double w) {
    m.dynamics.disturbance = {DisturbancePiece{std::numeric_limits<double>::infinity(),
                                               Zonotope(Eigen::VectorXd::Zero(2), w * Eigen::MatrixXd::Identity(2, 2))}};
    return x_kept_by_invariant_box(m, m.references.lower(), m.references.upper());
  };
  // S_i = X_i = [0, 1]^2, r ∈ [0.25, 0.75]^2: at x = 0, x' = r + w >= 0.25 − |w|; at x = 1,
  // x' = r − 1 + w <= −0.25 + |w|. Kept exactly when |w| <= 0.25.
  CHECK(with_w(0.1));
  CHECK(with_w(0.25));
  CHECK(!with_w(0.3));  // (x' = 0.25 − 0.3 < 0 at x = 0, r = 0.25, w = −0.3: it leaves)
}

TEST_CASE("invariant box: a rotating mode whose states leave X_i is not kept (closed-form trajectory)") {
  // e' = A e, A = [[-1, 4], [-4, -1]]: e(t) = e^{-t} R(4t) e0. From x0 = (0, 0) with r = (0.5, 0.5)
  // the state leaves X_i = [0, 2]^2 (x below 0): the argument must not claim it.
  Eigen::Matrix2d A;
  A << -1, 4, -4, -1;
  const auto m = planar(A, kUnit, Box(vec({0, 0}), vec({2, 2})), false);
  const Eigen::Vector2d e0(-0.5, -0.5);
  double lowest = 0.0;
  for (double t = 0; t < 3; t += 1e-3) {
    const double c = std::cos(4 * t), s = std::sin(4 * t), d = std::exp(-t);
    const Eigen::Vector2d e(d * (c * e0(0) + s * e0(1)), d * (-s * e0(0) + c * e0(1)));
    lowest = std::min({lowest, 0.5 + e(0), 0.5 + e(1)});
  }
  REQUIRE(lowest < -0.05);
  CHECK(!x_kept_by_invariant_box(m, vec({0.5, 0.5}), vec({0.5, 0.5})));
  // A weakly coupled, diagonally dominant A with S_i = X_i's corner box: the face test holds
  // when |a12| hi ≤ |a11| hi, e.g. a12 = 0.5 with equal widths.
  Eigen::Matrix2d B;
  B << -1, 0.5, 0.5, -1;
  const auto weak = planar(B, Box(vec({0.25, 0.25}), vec({0.75, 0.75})), kUnit, false);
  CHECK(x_kept_by_invariant_box(weak, vec({0.5, 0.5}), vec({0.5, 0.5})));
}
