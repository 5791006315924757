// Ball approximations, Pontryagin differences, convex-hull enclosures, other reductions.

#include <switchyard/sets.hpp>

#include <doctest/doctest.h>

#include "helpers.hpp"

#include <cmath>
#include <random>

using namespace switchyard;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
using sets_test::vec;
}  // namespace

TEST_CASE("outer and inner zonotopes of a disc: k = 2 gives the circumscribed / inscribed squares") {
  const Ball b(vec({1, -1}), 2);
  const auto outer = outer_zonotope(b, 2);
  CHECK(outer.zonotope.num_generators() == 2);
  CHECK(outer.zonotope.generators()(0, 0) == doctest::Approx(2));  // r tan(pi/4)
  CHECK(outer.zonotope.generators()(1, 1) == doctest::Approx(2));
  CHECK(outer.error_bound == doctest::Approx(2 * (std::sqrt(2.0) - 1)));
  const auto inner = inner_zonotope(b, 2);
  CHECK(inner.zonotope.generators()(0, 0) == doctest::Approx(std::sqrt(2.0)));  // r sin(pi/4)
  CHECK(inner.error_bound == doctest::Approx(2 * (1 - std::cos(M_PI / 4))));
  // The sides they claim: inner ⊆ ball (exact 2-D test); ball ⊆ outer checked on boundary points.
  CHECK(contains(b, inner.zonotope).holds());
  CHECK(contains(b, inner_zonotope(b, 16).zonotope).holds());
  const auto outer16 = outer_zonotope(b, 16);
  CHECK(outer16.error_bound < 2 * 0.005);
  for (int k = 0; k < 360; ++k) {
    const double a = 2 * M_PI * k / 360;
    CHECK(contains(outer16.zonotope, VectorXd(b.center() + 2 * vec({std::cos(a), std::sin(a)}))).holds());
  }
  // The error bound is attained up to rounding: a vertex of the outer polygon is at r + error.
  double far = 0;
  for (const auto& v : vertices_2d(outer16.zonotope)) far = std::max(far, (VectorXd(v) - b.center()).norm());
  CHECK(far == doctest::Approx(2 + outer16.error_bound));
}

TEST_CASE("ball approximations above 2-D are boxes") {
  const Ball b(VectorXd::Zero(4), 1);
  const auto o = outer_zonotope(b);
  CHECK(o.error_bound == doctest::Approx(1.0));  // sqrt(4) - 1
  CHECK(contains(interval_hull(o.zonotope), VectorXd(vec({1, 0, 0, 0}))).holds());
  const auto i = inner_zonotope(b);
  CHECK(i.zonotope.generators()(0, 0) == doctest::Approx(0.5));
  CHECK(contains(b, i.zonotope).holds());  // 16 vertices at distance 1 - slack
}

TEST_CASE("Pontryagin difference of a box and of an H-polytope minus a zonotope") {
  const Zonotope z(vec({1, 1}), (MatrixXd(2, 2) << 1, 0, 0, 0.5).finished());
  const auto d = pontryagin_difference(Box(vec({0, 0}), vec({4, 4})), z);
  REQUIRE(d);
  CHECK(d->lower() == vec({0, -0.5}));
  CHECK(d->upper() == vec({2, 2.5}));
  // x + Z ⊆ box for the corners of the difference.
  CHECK(contains(Box(vec({0, 0}), vec({4, 4})), translate(z, d->upper())).holds());
  CHECK_FALSE(pontryagin_difference(Box(vec({0, 0}), vec({1.5, 4})), z));  // too narrow
  const HPolytope h(MatrixXd::Identity(2, 2), vec({4, 4}));
  const HPolytope hd = pontryagin_difference(h, z);
  CHECK(hd.b() == vec({2, 2.5}));
}

TEST_CASE("convex_hull_enclosure of two unit squares") {
  const Zonotope a(vec({0, 0}), MatrixXd::Identity(2, 2));
  const Zonotope b(vec({4, 0}), MatrixXd::Identity(2, 2));
  const Zonotope h = convex_hull_enclosure(a, b);
  CHECK(h.center() == vec({2, 0}));
  CHECK(h.num_generators() == 5);
  CHECK(h.generators().col(2) == vec({-2, 0}));
  CHECK(contains(h, a).holds());
  CHECK(contains(h, b).holds());
  // Different generator counts: the extra generator of the longer one is kept.
  const Zonotope c(vec({0, 4}), (MatrixXd(2, 3) << 1, 0, 0.5, 0, 1, 0.5).finished());
  const Zonotope hc = convex_hull_enclosure(a, c);
  CHECK(contains(hc, a).holds());
  CHECK(contains(hc, c).holds());
}

TEST_CASE("reduce_order: Combastel keeps the longest generators, PCA encloses") {
  const Zonotope z(vec({0, 0}), (MatrixXd(2, 5) << 1, 3, 0, 2, 1, 1, 0, 0.5, 1, -2).finished());
  // 2-norms^2: 2, 9, 0.25, 5, 5 -> keep (3,0) and (2,1) (tie with (1,-2) by column),
  // box (1,1), (0,0.5), (1,-2) -> diag(2, 3.5).
  const Zonotope c = reduce_order(z, 2, ReductionMethod::Combastel);
  CHECK(c.generators() == (MatrixXd(2, 4) << 3, 2, 2, 0, 0, 1, 0, 3.5).finished());
  const Zonotope p = reduce_order(z, 2, ReductionMethod::Pca);
  CHECK(p.num_generators() == 4);
  CHECK(contains(reduce_order(z, 2, ReductionMethod::Girard), z).holds());
  CHECK(contains(c, z).holds());
  // PCA's rotation is in floating point: check containment with a relative margin.
  CHECK(contains(Zonotope(p.center(), p.generators() * (1 + 1e-12)), z).holds());
}

TEST_CASE("reduce_order is an outer approximation on random 3-D zonotopes (all methods)") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 50; ++k) {
    MatrixXd G(3, 12);
    for (Eigen::Index i = 0; i < G.size(); ++i) G.data()[i] = u(rng);
    const Zonotope z(VectorXd::Zero(3), G);
    for (auto m : {ReductionMethod::Girard, ReductionMethod::Combastel}) {
      const Zonotope r = reduce_order(z, 2, m);
      CHECK(r.num_generators() <= 6);
      // r touches z in the axis directions (the removed part's hull is tight), so in doubles
      // the exact test may only tie (Unknown); it must never disprove, and a 1e-12 inflation holds.
      CHECK(contains(r, z).verdict != Verdict::NotContained);
      CHECK(contains(Zonotope(r.center(), r.generators() * (1 + 1e-12)), z).holds());
    }
    const Zonotope p = reduce_order(z, 2, ReductionMethod::Pca);
    CHECK(contains(Zonotope(p.center(), p.generators() * (1 + 1e-12)), z).holds());
  }
}
