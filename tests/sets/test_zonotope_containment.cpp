// Zonotope ⊆ Zonotope, Box ⊆ Zonotope, point ∈ Zonotope, halfspaces(Zonotope): hand-made cases.

#include <switchyard/sets.hpp>

#include <doctest/doctest.h>

#include "helpers.hpp"

#include <limits>

using namespace switchyard;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
using sets_test::vec;
using sets_test::hexagon;
}  // namespace

TEST_CASE("point in the hexagon, by facets") {
  const auto r = contains(hexagon(), vec({1.5, 2.5}));
  CHECK(r.holds());
  CHECK(r.exact);
  CHECK(r.method == "facets");
  const auto c = contains(hexagon(), vec({1, 2}));  // the center: no facets needed
  CHECK(c.holds());
  CHECK(c.exact);
  CHECK(c.method == "center of the zonotope");
  CHECK(contains(Zonotope(vec({1, 2})), vec({1, 2})).holds());  // a point zonotope
  CHECK(contains(Zonotope(vec({1, 2})), vec({1, 2.5})).verdict == Verdict::NotContained);
  CHECK(contains(hexagon(), vec({3, 5})).holds());                         // a vertex
  CHECK(contains(hexagon(), vec({-1, 3.0001})).verdict == Verdict::NotContained);  // above edge y = x + 4
  CHECK(contains(hexagon(), vec({2, 0})).holds());                          // on edge y = x - 2
  CHECK(contains(hexagon(), vec({2.001, 0})).verdict == Verdict::NotContained);
}

TEST_CASE("point in a zonotope, by the LP (many facets requested away)") {
  ContainmentOptions lp_only;
  lp_only.max_facets = 0;
  const auto r = contains(hexagon(), vec({2, 0.5}), lp_only);
  CHECK(r.holds());
  CHECK(r.method == "lp");
  CHECK(r.exact);  // point membership LP is exact
  const auto n = contains(hexagon(), vec({2.5, 0}), lp_only);
  CHECK(n.verdict == Verdict::NotContained);
}

TEST_CASE("zonotope in zonotope: the hexagon shrunk and moved") {
  // Z/2 about the center: contained. Z/2 moved by (1.1, -1.1) pokes out of edge y = x - 2.
  const Zonotope half(vec({1, 2}), hexagon().generators() / 2);
  CHECK(contains(hexagon(), half).holds());
  const auto r = contains(hexagon(), translate(half, vec({1.1, -1.1})));
  CHECK(r.verdict == Verdict::NotContained);
  REQUIRE(r.witness);
  // The witness is a vertex of the inner set: (2.1, 0.9) + (1, 1.5) = (3.1, 2.4), beyond x <= 3.
  CHECK(r.witness->isApprox(vec({3.1, 2.4})));
  CHECK(contains(hexagon(), *r.witness).verdict == Verdict::NotContained);
  // Equal sets are contained (touching everywhere).
  CHECK(contains(hexagon(), hexagon()).holds());
  // The hexagon is not in its half.
  CHECK(contains(half, hexagon()).verdict == Verdict::NotContained);
}

TEST_CASE("zonotope in zonotope via LP: the unit square in a rotated bigger square") {
  // Outer: square with generators (1,1), (-1,1) = diamond |x|+|y| <= 2. Inner: [-1,1]^2 fits
  // exactly (corners on the edges). The LP finds Gamma = [[.5,.5],[-.5,.5]], t = 1.
  const Zonotope diamond(vec({0, 0}), (MatrixXd(2, 2) << 1, -1, 1, 1).finished());
  const Zonotope square(vec({0, 0}), MatrixXd::Identity(2, 2));
  CHECK(contains(diamond, square).holds());
  ContainmentOptions lp_only;
  lp_only.max_facets = 0;
  const auto lp = contains(diamond, Zonotope(vec({0, 0}), 0.9 * MatrixXd::Identity(2, 2)), lp_only);
  CHECK(lp.holds());
  CHECK(lp.method == "lp");
  CHECK_FALSE(lp.exact);
  CHECK(contains(diamond, Zonotope(vec({0.2, 0}), MatrixXd::Identity(2, 2)), lp_only).verdict == Verdict::NotContained);
}

TEST_CASE("3-D: cube in the cube, octahedral direction") {
  const Zonotope cube(VectorXd::Zero(3), MatrixXd::Identity(3, 3));
  const Zonotope small(vec({0.5, 0.5, 0.5}), 0.5 * MatrixXd::Identity(3, 3));
  CHECK(contains(cube, small).holds());
  CHECK(contains(cube, translate(small, vec({0, 0, 0.01}))).verdict == Verdict::NotContained);
  // Parallel outer generators (e_1 twice): the pair is skipped, the facets are still exact.
  const Zonotope dup(VectorXd::Zero(3), (MatrixXd(3, 4) << 0.5, 0.5, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1).finished());
  CHECK(contains(dup, small).holds());
  CHECK(contains(dup, small).exact);
}

TEST_CASE("Box in Zonotope") {
  CHECK(contains(hexagon(), Box(vec({0, 0}), vec({2, 3}))).holds());
  const auto r = contains(hexagon(), Box(vec({0, 0}), vec({3, 3})));  // (3, 0) is below y = x - 2
  CHECK(r.verdict == Verdict::NotContained);
  CHECK(*r.witness == vec({3, 0}));
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(contains(hexagon(), Box(vec({0, 0}), vec({1, inf}))).verdict == Verdict::NotContained);
  CHECK(contains(hexagon(), Box(vec({10, 0}), vec({10, 1}), Boundary::Open)).holds());  // empty
}

TEST_CASE("halfspaces of the hexagon: 6 facets") {
  const HPolytope h = halfspaces(hexagon());
  CHECK(h.num_constraints() == 6);
  for (const auto& v : vertices_2d(hexagon())) {
    const VectorXd x = v;
    CHECK(((h.A() * x - h.b()).array() <= 1e-12).all());
    CHECK((h.A() * x - h.b()).cwiseAbs().minCoeff() <= 1e-12);  // each vertex is on some facet
  }
  CHECK(contains(h, vec({1, 2})).holds());
  CHECK(contains(h, vec({3.01, 3})).verdict == Verdict::NotContained);
  CHECK_THROWS_AS(halfspaces(Zonotope(vec({0, 0}), (MatrixXd(2, 1) << 1, 1).finished())), std::invalid_argument);
}

TEST_CASE("ProductSet with a zonotope block") {
  ProductSet s(3);
  s.add({0, 1}, hexagon());
  CHECK(contains(s, Zonotope(vec({1, 2, 100}), (MatrixXd(3, 1) << 0.5, 0.5, 9).finished())).holds());
  const auto r = contains(s, Zonotope(vec({1, 2, 100}), (MatrixXd(3, 1) << 2.5, 0, 9).finished()));
  CHECK(r.verdict == Verdict::NotContained);
  REQUIRE(r.witness);
  CHECK(r.witness->size() == 3);
}
