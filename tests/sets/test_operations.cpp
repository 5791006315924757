// Operations with concrete numbers worked out by hand.

#include <switchyard/sets.hpp>

#include <doctest/doctest.h>

#include "helpers.hpp"

#include <algorithm>
#include <limits>
#include <random>

using namespace switchyard;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
using sets_test::vec;
using sets_test::hexagon;
}  // namespace

TEST_CASE("minkowski_sum of zonotopes concatenates generators and adds centers") {
  const Zonotope a = hexagon();
  const Zonotope b(vec({-1, 1}), (MatrixXd(2, 1) << 3, 4).finished());
  const Zonotope s = minkowski_sum(a, b);
  CHECK(s.center() == vec({0, 3}));
  CHECK(s.num_generators() == 4);
  CHECK(s.generators().col(3) == vec({3, 4}));
  CHECK_THROWS_AS(minkowski_sum(a, Zonotope(vec({0, 0, 0}))), std::invalid_argument);
}

TEST_CASE("minkowski_sum of boxes and of a zonotope with a box") {
  const Box a(vec({0, -1}), vec({1, 1}));
  const Box b(vec({2, 0}), vec({3, 0}));
  const Box s = minkowski_sum(a, b);
  CHECK(s.lower() == vec({2, -1}));
  CHECK(s.upper() == vec({4, 1}));
  const Zonotope z = minkowski_sum(hexagon(), b);  // b has zero width in coordinate 1
  CHECK(z.center() == vec({3.5, 2}));
  CHECK(z.num_generators() == 4);
  CHECK(z.generators().col(3) == vec({0.5, 0}));
}

TEST_CASE("linear_map, affine_map, translate") {
  const MatrixXd M = (MatrixXd(2, 2) << 0, -1, 1, 0).finished();  // rotation by 90 degrees
  const Zonotope r = linear_map(M, hexagon());
  CHECK(r.center() == vec({-2, 1}));
  CHECK(r.generators() == (MatrixXd(2, 3) << 0, -2, -1, 1, 0, 1).finished());
  const Zonotope a = affine_map(M, hexagon(), vec({1, 1}));
  CHECK(a.center() == vec({-1, 2}));
  const MatrixXd P = (MatrixXd(1, 2) << 1, 1).finished();  // to 1-D
  CHECK(linear_map(P, hexagon()).generators() == (MatrixXd(1, 3) << 1, 2, 2).finished());
  CHECK(translate(hexagon(), vec({1, -2})).center() == vec({2, 0}));
  CHECK(translate(Box(vec({0}), vec({1})), vec({2})).upper() == vec({3}));
  CHECK(translate(Ball(vec({0, 0}), 1), vec({2, 3})).center() == vec({2, 3}));
  const HPolytope h(MatrixXd::Identity(2, 2), vec({1, 1}));
  CHECK(translate(h, vec({2, 3})).b() == vec({3, 4}));
  CHECK_THROWS_AS(linear_map(MatrixXd::Identity(3, 3), hexagon()), std::invalid_argument);
  // A product that overflows is an error, not an infinite generator (for every row-chunk
  // layout of the kernel: 2, 6 and 11 rows; the overflow in the center or in a generator).
  for (Eigen::Index k : {2, 6, 11}) {
    CAPTURE(k);
    const double big = 0.75 * std::numeric_limits<double>::max();
    MatrixXd G = MatrixXd::Ones(3, 5);
    MatrixXd S = MatrixXd::Ones(k, 3);
    CHECK_NOTHROW(linear_map(S, Zonotope(vec({1, 1, 1}), G)));
    S(k - 1, 0) = big;
    S(k - 1, 1) = big;
    CHECK_THROWS_AS(linear_map(S, Zonotope(vec({1, 1, 0}), MatrixXd::Zero(3, 5))), std::invalid_argument);
    CHECK_THROWS_AS(linear_map(S, Zonotope(vec({0, 0, 0}), G)), std::invalid_argument);
  }
}

TEST_CASE("cartesian_product and project") {
  const Zonotope p = cartesian_product(hexagon(), Zonotope(vec({5}), (MatrixXd(1, 1) << 2).finished()));
  CHECK(p.dim() == 3);
  CHECK(p.center() == vec({1, 2, 5}));
  CHECK(p.generators() == (MatrixXd(3, 4) << 1, 0, 1, 0, 0, 2, 1, 0, 0, 0, 0, 2).finished());
  const Zonotope q = project(p, {2, 0});
  CHECK(q.center() == vec({5, 1}));
  CHECK(q.num_generators() == 4);  // columns are kept
  CHECK(q.generators() == (MatrixXd(2, 4) << 0, 0, 0, 2, 1, 0, 1, 0).finished());
  const Box b = cartesian_product(Box(vec({0}), vec({1})), Box(vec({2, 3}), vec({4, 5})));
  CHECK(b.lower() == vec({0, 2, 3}));
  CHECK(project(b, {1}).upper() == vec({4}));
  CHECK(project(Ball(vec({1, 2, 3}), 2), {2}).center() == vec({3}));
  CHECK_THROWS_AS(project(p, {3}), std::invalid_argument);
  CHECK_THROWS_AS(project(p, {}), std::invalid_argument);
}

TEST_CASE("interval_hull of the hexagon is [-1, 3] x [-1, 5]") {
  const Box h = interval_hull(hexagon());
  CHECK(h.lower() == vec({-1, -1}));
  CHECK(h.upper() == vec({3, 5}));
  const Box hb = interval_hull(Ball(vec({1, 0}), 2, Boundary::Open));
  CHECK(hb.lower() == vec({-1, -2}));
  CHECK(hb.boundary() == Boundary::Open);
}

TEST_CASE("support functions") {
  // h(d) = d.c + |d.g1| + |d.g2| + |d.g3| with d = (1, -1): -1 + 1 + 2 + 0 = 2
  CHECK(support(hexagon(), vec({1, -1})) == 2.0);
  CHECK(support(hexagon(), vec({0, 1})) == 5.0);
  CHECK(support_upper(hexagon(), vec({0, 1})) >= 5.0);
  CHECK(support_lower(hexagon(), vec({0, 1})) <= 5.0);
  CHECK(support_upper(hexagon(), vec({1, -1})) == 2.0);  // integers: no rounding
  CHECK(support_lower(hexagon(), vec({1, -1})) == 2.0);
  CHECK(support_point(hexagon(), vec({1, -1})) == vec({3, 1}));  // signs (+1, -1, +1)
  // 0.1 is not a double, but the bounds must bracket the floating-point value.
  const Zonotope z(vec({0.1}), (MatrixXd(1, 1) << 0.2).finished());
  CHECK(support_lower(z, vec({1})) <= support(z, vec({1})));
  CHECK(support_upper(z, vec({1})) >= support(z, vec({1})));
  CHECK(support_upper(z, vec({1})) > support_lower(z, vec({1})));
  CHECK(support(Box(vec({-1, 0}), vec({2, 3})), vec({1, -1})) == 2.0);
  CHECK(support(Ball(vec({1, 1}), 2), vec({3, 4})) == 17.0);  // 7 + 2 * 5
  CHECK_THROWS_AS(support(hexagon(), vec({1})), std::invalid_argument);
}

TEST_CASE("vertices_2d of the hexagon, counter-clockwise") {
  // Generators by angle: (1,0) at 0, (1,1) at 45 deg, (0,2) at 90 deg. Lowest vertex
  // c - sum = (1,2) - (2,3) = (-1,-1); then +2(1,0) -> (1,-1); +2(1,1) -> (3,1); then the
  // opposite chain: (3,5), (1,5), (-1,3).
  const auto v = vertices_2d(hexagon());
  REQUIRE(v.size() == 6);
  const std::vector<Eigen::Vector2d> expected = {{-1, -1}, {1, -1}, {3, 1}, {3, 5}, {1, 5}, {-1, 3}};
  for (std::size_t k = 0; k < 6; ++k) CHECK(v[k] == expected[k]);
  // CCW: positive signed area; a zonotope's area is 4 sum_{i<j} |det(g_i, g_j)| = 4 (2 + 1 + 2) = 20.
  double area2 = 0;
  for (std::size_t k = 0; k < 6; ++k) area2 += v[k].x() * v[(k + 1) % 6].y() - v[(k + 1) % 6].x() * v[k].y();
  CHECK(area2 == 40.0);
}

TEST_CASE("vertices_2d merges parallel generators and drops zeros") {
  const Zonotope z(vec({0, 0}), (MatrixXd(2, 4) << 1, -2, 0, 0, 1, -2, 0, 1).finished());
  // (1,1) and (-2,-2) are parallel: one direction (3,3); (0,0) dropped; (0,1).
  const auto v = vertices_2d(z);
  REQUIRE(v.size() == 4);
  CHECK(v[0] == Eigen::Vector2d(-3, -4));
  CHECK(v[1] == Eigen::Vector2d(3, 2));
  CHECK(v[2] == Eigen::Vector2d(3, 4));
  CHECK(v[3] == Eigen::Vector2d(-3, -2));
  CHECK(vertices_2d(Zonotope(vec({1, 2}))).size() == 1);
  CHECK_THROWS_AS(vertices_2d(Zonotope(vec({1, 2, 3}))), std::invalid_argument);
}

TEST_CASE("reduce_order Girard: boxes the generators with the smallest ||g||_1 - ||g||_inf") {
  // 2-D, 5 generators, order 2 -> at most 4: keep 2, box 3.
  // Scores: (1,1):1, (3,0):0, (0,0.5):0, (2,1):1, (1,-2):1 -> keep (1,1) and (2,1) (ties by column),
  // box (3,0), (0,0.5), (1,-2) -> diag(4, 2.5).
  const Zonotope z(vec({0, 0}), (MatrixXd(2, 5) << 1, 3, 0, 2, 1, 1, 0, 0.5, 1, -2).finished());
  const Zonotope r = reduce_order(z, 2);
  CHECK(r.num_generators() == 4);
  CHECK(r.generators() == (MatrixXd(2, 4) << 1, 2, 4, 0, 1, 1, 0, 2.5).finished());
  CHECK(reduce_order(z, 3).num_generators() == 5);  // already small enough
  const Zonotope box = reduce_order(z, 1);
  CHECK(box.generators() == (MatrixXd(2, 2) << 7, 0, 0, 4.5).finished());
  CHECK_THROWS_AS(reduce_order(z, 0.5), std::invalid_argument);
}

TEST_CASE("reduce_order: a temporary (storage reused in place) gives the same zonotope bit for bit") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Eigen::Index n = 1; n <= 10; ++n)
    for (Eigen::Index m : {Eigen::Index{0}, n, 3 * n + 1, 7 * n + 3}) {
      MatrixXd G(n, m);
      for (Eigen::Index i = 0; i < G.size(); ++i) G.data()[i] = u(rng);
      if (m > 2) G.col(m / 2) = G.col(1);  // equal scores: ties go to the lower column
      if (m > 0) G.col(0).setZero();      // a zero generator
      VectorXd c(n);
      for (Eigen::Index i = 0; i < n; ++i) c(i) = u(rng);
      const Zonotope z(c, G);
      for (ReductionMethod method : {ReductionMethod::Girard, ReductionMethod::Combastel})
        for (double order : {1.0, 1.5, 2.0, 3.0}) {
          CAPTURE(n);
          CAPTURE(m);
          CAPTURE(order);
          const Zonotope a = reduce_order(z, order, method);
          const Zonotope b = reduce_order(Zonotope(z), order, method);
          CHECK(a.center() == b.center());
          CHECK(a.generators().rows() == b.generators().rows());
          REQUIRE(a.generators().cols() == b.generators().cols());
          CHECK(a.generators() == b.generators());
        }
    }
}

TEST_CASE("to_zonotope and halfspaces of a box") {
  const Box b(vec({0, 1, -2}), vec({2, 1, 2}));
  const Zonotope z = to_zonotope(b);
  CHECK(z.center() == vec({1, 1, 0}));
  CHECK(z.generators() == (MatrixXd(3, 2) << 1, 0, 0, 0, 0, 2).finished());
  const double inf = std::numeric_limits<double>::infinity();
  const HPolytope h = halfspaces(Box(vec({0, -inf}), vec({1, 3})));
  CHECK(h.num_constraints() == 3);
  CHECK(h.b() == vec({1, 0, 3}));
  CHECK_THROWS_AS(to_zonotope(Box(vec({0, -inf}), vec({1, 3}))), std::invalid_argument);
}

TEST_CASE("support_upper along an axis: the same bits as the general path, and an upper bound") {
  // ±e_m takes a fast path; ±2 e_m takes the general kernels, and scaling by 2 is exact in
  // every product and sum, so the two must agree bit for bit (times 2).
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (Eigen::Index n : {1, 2, 3, 4, 5, 7, 8, 9, 17})
    for (Eigen::Index m : {0, 1, 3, 4, 5, 9, 17}) {
      VectorXd c(n);
      MatrixXd G(n, m);
      for (Eigen::Index i = 0; i < n; ++i) c(i) = u(gen);
      for (Eigen::Index i = 0; i < G.size(); ++i) G.data()[i] = u(gen);
      const Zonotope z(c, G);
      std::vector<double> hi(static_cast<std::size_t>(n)), lo(static_cast<std::size_t>(n));
      axis_supports_upper(z, hi.data(), lo.data());
      for (Eigen::Index k = 0; k < n; ++k) {
        CHECK(hi[static_cast<std::size_t>(k)] == support_upper(z, VectorXd::Unit(n, k)));
        CHECK(lo[static_cast<std::size_t>(k)] == support_upper(z, -VectorXd::Unit(n, k)));
      }
      for (Eigen::Index k = 0; k < n; ++k)
        for (double sign : {1.0, -1.0}) {
          CAPTURE(n);
          CAPTURE(m);
          CAPTURE(k);
          VectorXd e = VectorXd::Zero(n), e2 = VectorXd::Zero(n);
          e(k) = sign;
          e2(k) = 2.0 * sign;
          const double fast = support_upper(z, e);
          CHECK(2.0 * fast == support_upper(z, e2));
          long double exact = static_cast<long double>(sign) * c(k);
          for (Eigen::Index j = 0; j < m; ++j) exact += std::abs(static_cast<long double>(G(k, j)));
          // (the long double sum carries an error of ~1e-19 relative)
          CHECK(static_cast<long double>(fast) >= exact - 1e-17L * (1.0L + std::abs(exact)));
          CHECK(static_cast<long double>(fast) <= exact + 1e-12L);
        }
    }
}

TEST_CASE("support_upper along one or two coordinates: the same bits as the general path") {
  // Directions with one non-zero entry take a fast path (and a sum of two terms is the same in
  // the kernels' order as in any other). Embedded in two more
  // dimensions whose center and generator entries are zero, the same direction with two more
  // non-zero entries takes the general kernels, and their products are exact zeros: the two
  // must agree bit for bit.
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (Eigen::Index n : {2, 3, 4, 5, 7, 8})
    for (Eigen::Index m : {0, 1, 3, 4, 5, 9, 17, 40}) {
      VectorXd c(n);
      MatrixXd G(n, m);
      for (Eigen::Index i = 0; i < n; ++i) c(i) = u(gen);
      for (Eigen::Index i = 0; i < G.size(); ++i) G.data()[i] = u(gen);
      VectorXd c1 = VectorXd::Zero(n + 2);
      MatrixXd G1 = MatrixXd::Zero(n + 2, m);
      c1.head(n) = c;
      G1.topRows(n) = G;
      const Zonotope z(c, G), z1(c1, G1);
      for (int trial = 0; trial < 6; ++trial) {
        const auto p = static_cast<Eigen::Index>(gen() % static_cast<std::uint64_t>(n));
        auto q = static_cast<Eigen::Index>(gen() % static_cast<std::uint64_t>(n));
        if (q == p) q = (p + 1) % n;
        VectorXd d = VectorXd::Zero(n);
        d(p) = u(gen);
        if (trial % 2 == 0) d(q) = u(gen);
        VectorXd d1 = VectorXd::Zero(n + 2);
        d1.head(n) = d;
        d1(n) = 1.0;
        d1(n + 1) = -1.0;
        CAPTURE(n);
        CAPTURE(m);
        CHECK(support_upper(z, d) == support_upper(z1, d1));
        CHECK(support_upper(z, d) >= support(z, d));
      }
    }
}

TEST_CASE("support_upper_unguarded inside a RoundUpward guard: support_upper's bits") {
  // One guard around many calls (the loops of reach) must give what each guarded call gives,
  // for axis directions (the fast path) and general ones, and stay an upper bound.
  std::mt19937_64 gen(19);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (Eigen::Index n : {1, 3, 5, 8})
    for (Eigen::Index m : {0, 2, 5, 13}) {
      VectorXd c(n);
      MatrixXd G(n, m);
      for (Eigen::Index i = 0; i < n; ++i) c(i) = u(gen);
      for (Eigen::Index i = 0; i < G.size(); ++i) G.data()[i] = u(gen);
      const Zonotope z(c, G);
      std::vector<VectorXd> dirs;
      for (Eigen::Index k = 0; k < n; ++k) dirs.push_back(VectorXd::Unit(n, k) * (k % 2 ? -1.0 : 1.0));
      for (int t = 0; t < 4; ++t) dirs.push_back(VectorXd::NullaryExpr(n, [&] { return u(gen); }));
      std::vector<double> guarded, inside(dirs.size());
      for (const auto& d : dirs) guarded.push_back(support_upper(z, d));
      {
        RoundUpward up;
        for (std::size_t q = 0; q < dirs.size(); ++q) inside[q] = support_upper_unguarded(z, dirs[q]);
      }
      CAPTURE(n);
      CAPTURE(m);
      CHECK(inside == guarded);
      for (std::size_t q = 0; q < dirs.size(); ++q) {
        // h_Z(d) in long double (its own error ~1e-19 relative, far below the bound's slack)
        const VectorXd& d = dirs[q];
        long double exact = 0.0L, scale = 1.0L;
        for (Eigen::Index i = 0; i < n; ++i) exact += static_cast<long double>(c(i)) * d(i);
        for (Eigen::Index j = 0; j < m; ++j) {
          long double gd = 0.0L;
          for (Eigen::Index i = 0; i < n; ++i) gd += static_cast<long double>(G(i, j)) * d(i);
          exact += std::abs(gd);
          scale += std::abs(gd);
        }
        CHECK(static_cast<long double>(inside[q]) >= exact - 1e-17L * (scale + std::abs(exact)));
      }
    }
  CHECK_THROWS_AS(support_upper_unguarded(Zonotope(VectorXd::Zero(2), MatrixXd::Identity(2, 2)), VectorXd::Zero(3)),
                  std::invalid_argument);
}
