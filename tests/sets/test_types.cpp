// Construction and invariants of the set types.

#include <switchyard/sets.hpp>

#include <doctest/doctest.h>

#include <limits>

using namespace switchyard;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
const double inf = std::numeric_limits<double>::infinity();
const double qnan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST_CASE("Box: accessors, center, radius, boundedness") {
  Box b(VectorXd::Constant(2, -1.0), (VectorXd(2) << 3.0, 1.0).finished());
  CHECK(b.dim() == 2);
  CHECK(b.boundary() == Boundary::Closed);
  CHECK(b.center() == (VectorXd(2) << 1.0, 0.0).finished());
  CHECK(b.radius() == (VectorXd(2) << 2.0, 1.0).finished());
  CHECK(b.is_bounded());
  Box free(VectorXd::Constant(2, -inf), (VectorXd(2) << inf, 2.0).finished(), Boundary::Open);
  CHECK_FALSE(free.is_bounded());
  CHECK_FALSE(free.is_bounded(0));
  CHECK_FALSE(free.is_bounded(1));  // lower is -inf
  CHECK_THROWS_AS(free.center(), std::invalid_argument);
  Box u = Box::unbounded(3);
  CHECK(u.dim() == 3);
  CHECK(u.lower()(2) == -inf);
}

TEST_CASE("Box: bad input throws") {
  CHECK_THROWS_AS(Box(VectorXd::Constant(2, 1.0), VectorXd::Constant(2, 0.0)), std::invalid_argument);
  CHECK_THROWS_AS(Box(VectorXd::Constant(2, qnan), VectorXd::Constant(2, 0.0)), std::invalid_argument);
  CHECK_THROWS_AS(Box(VectorXd::Constant(2, 0.0), VectorXd::Constant(3, 1.0)), std::invalid_argument);
  CHECK_THROWS_AS(Box(VectorXd::Constant(1, inf), VectorXd::Constant(1, inf)), std::invalid_argument);
  CHECK_THROWS_AS(Box(VectorXd(0), VectorXd(0)), std::invalid_argument);
  CHECK_NOTHROW(Box(VectorXd::Constant(1, 2.0), VectorXd::Constant(1, 2.0)));  // zero width
}

TEST_CASE("Zonotope: accessors and bad input") {
  Zonotope z(VectorXd::Zero(2), (MatrixXd(2, 3) << 1, 0, 1, 0, 1, 1).finished());
  CHECK(z.dim() == 2);
  CHECK(z.num_generators() == 3);
  CHECK(z.order() == doctest::Approx(1.5));
  Zonotope p(VectorXd::Ones(3));
  CHECK(p.num_generators() == 0);
  CHECK(p.generators().rows() == 3);
  CHECK_THROWS_AS(Zonotope(VectorXd::Zero(2), MatrixXd::Zero(3, 1)), std::invalid_argument);
  CHECK_THROWS_AS(Zonotope(VectorXd::Constant(2, qnan), MatrixXd::Zero(2, 1)), std::invalid_argument);
  CHECK_THROWS_AS(Zonotope(VectorXd::Zero(2), MatrixXd::Constant(2, 1, inf)), std::invalid_argument);
}

TEST_CASE("Ball and HPolytope: bad input") {
  CHECK_THROWS_AS(Ball(VectorXd::Zero(2), -1.0), std::invalid_argument);
  CHECK_THROWS_AS(Ball(VectorXd::Zero(2), inf), std::invalid_argument);
  CHECK_THROWS_AS(HPolytope(MatrixXd::Identity(2, 2), VectorXd::Zero(3)), std::invalid_argument);
  CHECK_THROWS_AS(HPolytope(MatrixXd::Identity(2, 2), VectorXd::Constant(2, -inf)), std::invalid_argument);
  CHECK_NOTHROW(HPolytope(MatrixXd::Identity(2, 2), VectorXd::Constant(2, inf)));
}

TEST_CASE("ProductSet: blocks and their validation") {
  ProductSet s(8);
  s.add({0, 1}, Ball(VectorXd::Zero(2), 4.0, Boundary::Open));
  s.add({2, 3}, Ball(VectorXd::Zero(2), 4.0, Boundary::Open));
  s.add({4, 5, 6, 7}, Ball(VectorXd::Zero(4), 0.2, Boundary::Open));
  CHECK(s.blocks().size() == 3);
  CHECK(s.dim() == 8);
  ProductSet t(3);
  CHECK_THROWS_AS(t.add({0, 3}, Box::unbounded(2)), std::invalid_argument);     // out of range
  CHECK_THROWS_AS(t.add({0, 0}, Box::unbounded(2)), std::invalid_argument);     // repeated
  CHECK_THROWS_AS(t.add({0, 1}, Box::unbounded(3)), std::invalid_argument);     // wrong dim
  t.add({1}, Box::unbounded(1));
  CHECK_THROWS_AS(t.add({1, 2}, Box::unbounded(2)), std::invalid_argument);     // already used
}

TEST_CASE("Interval: outward rounding of 0.1 + 0.2") {
  const Interval a(0.1), b(0.2);
  const Interval s = a + b;
  CHECK(s.lower() < s.upper());  // 0.1 + 0.2 is not a double: the enclosure has width
  CHECK(width(s) > 0);
  CHECK(mid(s) == doctest::Approx(0.3));
  CHECK(hull(a, b).lower() == 0.1);
  CHECK(hull(a, b).upper() == 0.2);
  IntervalVector v(2);
  v << Interval(1.0, 2.0), Interval(-1.0, 1.0);
  const IntervalVector w = v + v;
  CHECK(w(0).lower() == 2.0);
  CHECK(w(1).upper() == 2.0);
}
