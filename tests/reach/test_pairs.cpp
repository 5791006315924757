// Closed-form R^ij (scalar and diagonal systems) against analyse_pair and a brute-force grid.
#include <doctest/doctest.h>

#include "helpers.hpp"

using namespace reach_test;

namespace {
// 2-D diagonal mode, x' = -diag(a) (x - r), S(r) = r + box(eps) (moving) or fixed box.
SetpointMode diag_mode(const char* name, Eigen::Vector2d a, Box refs, Eigen::Vector2d lo, Eigen::Vector2d hi,
                       bool moving) {
  SetpointMode m{.name = name,
                 .state_names = {"x", "y"},
                 .references = refs,
                 .equilibrium_offset = Eigen::VectorXd::Zero(2),
                 .equilibrium_map = Eigen::MatrixXd::Identity(2, 2),
                 .tracked = {0, 1},
                 .dynamics = {(-a).asDiagonal().toDenseMatrix(), Eigen::MatrixXd::Zero(2, 1), {}},
                 .initial_base = ProductSet(2),
                 .initial_shift = moving ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(2, 2)) : Eigen::MatrixXd(Eigen::MatrixXd::Zero(2, 2)),
                 .constraints = ProductSet(2)};
  m.initial_base.add({0, 1}, Box(lo, hi, Boundary::Open));
  m.constraints.add({0, 1}, Box(vec({-100, -100}), vec({100, 100}), Boundary::Open));
  return m;
}
}  // namespace

TEST_CASE("diagonal: R^ij is the product (L, U) x R_j, found to 1e-3, and every point of it is consistent") {
  SetpointMode from = diag_mode("from", {1.0, 2.0}, Box(vec({-10, -10}), vec({10, 10})), {-1, -1}, {1, 1}, true);
  SetpointMode to = diag_mode("to", {1.0, 1.0}, Box(vec({0, 0}), vec({1, 1})), {2, -1}, {5, 1}, false);
  const ModeTube tube = mode_tube(from);
  const auto pa = analyse_pair(from, to, tube);
  CAPTURE(pa.reason);
  REQUIRE(pa.shape == ProductShape::Product);
  // Exact R^ij = (2, 5) x (-1, 1) x R_j: the equilibrium must be strictly inside the target.
  CHECK(pa.from_refs->lower()(0) == doctest::Approx(2.0).epsilon(1e-3));
  CHECK(pa.from_refs->upper()(0) == doctest::Approx(5.0).epsilon(1e-3));
  CHECK(pa.from_refs->lower()(1) == doctest::Approx(-1.0).epsilon(1e-3));
  CHECK(pa.from_refs->upper()(1) == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(pa.from_refs->lower()(0) > 2.0);  // sound: never beyond the exact set
  CHECK(pa.from_refs->upper()(1) < 1.0);
  CHECK(pa.to_refs->lower().isApprox(to.references.lower()));
  // Brute force: a grid of per-point tests agrees with the box, on both sides of each face.
  int in_box = 0, outside_not = 0;
  for (double x = -1; x <= 8; x += 0.25)
    for (double y = -2; y <= 2; y += 0.125) {
      const auto r = consistent_switch(from, to, vec({x, y}), vec({0.5, 0.5}), tube);
      const bool inside = x > 2 && x < 5 && y > -1 && y < 1;
      const bool boxed = contains(*pa.from_refs, vec({x, y})).holds();
      if (boxed) {
        CHECK(r.verdict == Consistency::Consistent);
        ++in_box;
      }
      if (!inside && !(x == 2 || x == 5 || y == -1 || y == 1)) {
        CHECK(r.verdict == Consistency::NotConsistent);
        ++outside_not;
      }
      if (r.verdict == Consistency::Consistent) {
        CHECK(inside);
        // t* closed form per axis: e^{-a t} < dist / eps (eps = 1).
        const double dx = std::min(x - 2, 5 - x), dy = std::min(y + 1, 1 - y);
        const double tx = dx >= 1 ? 0 : std::log(1 / dx), ty = dy >= 1 ? 0 : std::log(1 / dy) / 2;
        CHECK(r.entry_upper >= std::max(tx, ty) - 1e-12);
        CHECK(r.entry_upper <= std::max(tx, ty) + 0.1 + 1e-9);
      }
    }
  CHECK(in_box > 50);
  CHECK(outside_not > 50);
}

TEST_CASE("scalar moving target: R^ij = {|r - r'| < 2} is NotProduct, with a checked witness; largest product inside") {
  SetpointMode from = scalar_mode("from", 1.0, Box(vec({-10}), vec({10})), 1.0, true);
  SetpointMode to = scalar_mode("to", 1.0, Box(vec({-10}), vec({10})), 2.0, true);
  const ModeTube tube = mode_tube(from);
  PairOptions po;
  po.largest_product_when_not_product = true;
  const auto pa = analyse_pair(from, to, tube, po);
  CAPTURE(pa.reason);
  REQUIRE(pa.shape == ProductShape::NotProduct);
  REQUIRE(pa.largest_product);
  const auto& [bi, bj] = *pa.largest_product;
  // The product box must be inside {|r - r'| < 2}: max |r - r'| over the box < 2.
  const double spread = std::max(std::abs(bi.upper()(0) - bj.lower()(0)), std::abs(bj.upper()(0) - bi.lower()(0)));
  CHECK(spread < 2.0);
  CHECK(spread > 1.9);  // and nearly as large as it can be (widths summing to 2)
  // Brute force on both sides of the boundary.
  for (double d : {-2.5, -2.05, -1.95, -1.0, 0.0, 1.0, 1.95, 2.05, 2.5}) {
    const auto r = consistent_switch(from, to, vec({1.0}), vec({1.0 + d}), tube);
    CAPTURE(d);
    if (std::abs(d) < 2) CHECK(r.verdict == Consistency::Consistent);
    else CHECK(r.verdict == Consistency::NotConsistent);
  }
}
