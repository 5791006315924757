// Containment with concrete numbers worked out by hand.

#include <switchyard/sets.hpp>

#include <doctest/doctest.h>

#include <limits>

using namespace switchyard;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
const double inf = std::numeric_limits<double>::infinity();
VectorXd vec(std::initializer_list<double> v) {
  VectorXd r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) r(i++) = x;
  return r;
}
Zonotope hexagon() { return Zonotope(vec({1, 2}), (MatrixXd(2, 3) << 1, 0, 1, 0, 2, 1).finished()); }
}  // namespace

TEST_CASE("Zonotope in Box: the hexagon's hull is [-1,3] x [-1,5]") {
  const auto r = contains(Box(vec({-1, -1}), vec({3, 5})), hexagon());
  CHECK(r.verdict == Verdict::Contained);
  CHECK(r.holds());
  CHECK(r.exact);
  // Touching is not enough for an Open box.
  const auto o = contains(Box(vec({-1, -1}), vec({3, 5}), Boundary::Open), hexagon());
  CHECK(o.verdict == Verdict::NotContained);
  REQUIRE(o.witness);
  // Free coordinates: an open box with infinite bounds in y, strict margin in x.
  CHECK(contains(Box(vec({-1.5, -inf}), vec({3.5, inf}), Boundary::Open), hexagon()).holds());
  // x upper bound 2.9 < 3: not contained, witness = vertex with x = 3.
  const auto n = contains(Box(vec({-1, -1}), vec({2.9, 5})), hexagon());
  CHECK(n.verdict == Verdict::NotContained);
  REQUIRE(n.witness);
  CHECK((*n.witness)(0) == 3.0);
  // Lower bound violated in y: witness has y = -1.
  const auto m = contains(Box(vec({-1, -0.5}), vec({3, 5})), hexagon());
  CHECK(m.verdict == Verdict::NotContained);
  CHECK((*m.witness)(1) == -1.0);
  CHECK_THROWS_AS(contains(Box::unbounded(3), hexagon()), std::invalid_argument);
}

TEST_CASE("Zonotope in Box: 0.1 + 0.2 against 0.3 is decided soundly") {
  // The exact real 0.1 + 0.2 (of the doubles) is above the double 0.3... the test must not
  // claim containment of [0.1 - 0.2, 0.1 + 0.2] in [-0.1, 0.3] unless it holds exactly.
  const Zonotope z(vec({0.1}), (MatrixXd(1, 1) << 0.2).finished());
  const auto r = contains(Box(vec({-1}), vec({0.3})), z);
  // double(0.1) + double(0.2) = 0.3000000000000000166... > double(0.3) = 0.2999999999999999888...
  // Not contained; the downward-rounded sum equals double(0.3), so the test cannot prove it either.
  CHECK(r.verdict == Verdict::Unknown);
  CHECK(r.exact);
  CHECK(contains(Box(vec({-1}), vec({0.30000000000000005})), z).holds());
}

TEST_CASE("Zonotope in HPolytope") {
  // x + y <= 8 touches the hexagon at (3,5); x + y <= 7.5 does not hold.
  const HPolytope h((MatrixXd(1, 2) << 1, 1).finished(), vec({8}));
  CHECK(contains(h, hexagon()).holds());
  CHECK(contains(HPolytope(h.A(), h.b(), Boundary::Open), hexagon()).verdict == Verdict::NotContained);
  const auto r = contains(HPolytope(h.A(), vec({7.5})), hexagon());
  CHECK(r.verdict == Verdict::NotContained);
  CHECK(*r.witness == vec({3, 5}));
  CHECK(contains(HPolytope(h.A(), vec({inf})), hexagon()).holds());
}

TEST_CASE("Zonotope in Ball") {
  // Hexagon vertices relative to (1,2): (-2,-3), (0,-3), (2,-1) and negatives: the farthest are
  // at distance sqrt(13).
  CHECK(contains(Ball(vec({1, 2}), std::sqrt(13.0) + 1e-9), hexagon()).holds());
  const auto r = contains(Ball(vec({1, 2}), 3.6), hexagon());  // sqrt(13) = 3.6055
  CHECK(r.verdict == Verdict::NotContained);
  CHECK(r.exact);
  // Open ball of radius exactly 5 around (1,2) - 3-4-5: the segment end (4, 6) is on the sphere.
  const Zonotope seg(vec({1, 2}), (MatrixXd(2, 1) << 3, 4).finished());
  CHECK(contains(Ball(vec({1, 2}), 5), seg).holds());
  CHECK(contains(Ball(vec({1, 2}), 5, Boundary::Open), seg).verdict == Verdict::NotContained);
  // 3-D cube [-1,1]^3 in the ball of radius sqrt(3): corners on the sphere.
  const Zonotope cube(VectorXd::Zero(3), MatrixXd::Identity(3, 3));
  CHECK(contains(Ball(VectorXd::Zero(3), 1.7321), cube).holds());
  CHECK(contains(Ball(VectorXd::Zero(3), 1.732), cube).verdict == Verdict::NotContained);
}

TEST_CASE("Points") {
  CHECK(contains(Box(vec({0, 0}), vec({1, 1})), vec({1, 0.5})).holds());
  CHECK(contains(Box(vec({0, 0}), vec({1, 1}), Boundary::Open), vec({1, 0.5})).verdict == Verdict::NotContained);
  CHECK(contains(Ball(vec({0, 0}), 5), vec({3, 4})).holds());
  CHECK(contains(Ball(vec({0, 0}), 5, Boundary::Open), vec({3, 4})).verdict == Verdict::NotContained);
  CHECK(contains(HPolytope((MatrixXd(1, 2) << 1, 1).finished(), vec({1})), vec({0.5, 0.5})).holds());
  CHECK_THROWS_AS(contains(Box(vec({0, 0}), vec({1, 1})), vec({0.5})), std::invalid_argument);
  CHECK_THROWS_AS(contains(Box(vec({0, 0}), vec({1, 1})), vec({0.5, std::nan("")})), std::invalid_argument);
}

TEST_CASE("ProductSet: the paper's S_1-like set and a full-dimensional witness") {
  ProductSet s(4);
  s.add({0, 1}, Ball(vec({0, 0}), 4, Boundary::Open));
  s.add({3}, Box(vec({-1}), vec({1})));  // coordinate 2 is free
  const Zonotope z(vec({1, 1, 100, 0}), (MatrixXd(4, 2) << 1, 0, 0, 1, 50, 0, 0, 0.5).finished());
  // (x, y) in (1,1) + [-1,1] x [-1,1]: farthest corner (2,2), |.| = 2.83 < 4; coordinate 3 in [-0.5, 0.5].
  CHECK(contains(s, z).holds());
  const Zonotope w(vec({1, 1, 0, 0}), (MatrixXd(4, 2) << 1, 0, 0, 0, 0, 0, 0, 2).finished());
  const auto r = contains(s, w);
  CHECK(r.verdict == Verdict::NotContained);
  REQUIRE(r.witness);
  CHECK(r.witness->size() == 4);
  CHECK(std::abs((*r.witness)(3)) == 2.0);
  CHECK(contains(s, vec({0, 0, 1e9, 1})).holds());
  CHECK(contains(s, vec({0, 0, 1e9, 1.5})).verdict == Verdict::NotContained);
}

TEST_CASE("Box in Box") {
  CHECK(contains(Box(vec({0, 0}), vec({2, 2})), Box(vec({0, 1}), vec({2, 2}))).holds());
  CHECK(contains(Box(vec({0, 0}), vec({2, 2}), Boundary::Open), Box(vec({0, 1}), vec({2, 2}), Boundary::Open)).holds());
  const auto r = contains(Box(vec({0, 0}), vec({2, 2}), Boundary::Open), Box(vec({0, 1}), vec({2, 2})));
  CHECK(r.verdict == Verdict::NotContained);
  CHECK((*r.witness)(0) == 0.0);
}
