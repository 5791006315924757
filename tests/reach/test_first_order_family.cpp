// Completeness and soundness of analyse_pair on random libraries of first-order modes, against
// their closed-form truth (first_order_oracle.hpp). docs/reach.md, "Completeness on
// first-order families".
#include <doctest/doctest.h>

#include <cstdlib>

#include <fmt/format.h>

#include "first_order_family.hpp"

using namespace first_order;

namespace {

// The oracle on cases worked by hand.
Mode one_axis_pair_mode(double slo, double shi, bool moving, double xlo, double xhi, bool x_closed, int k = 1) {
  Mode m;
  m.k = {k, k};
  m.s_lo = {slo, slo};
  m.s_hi = {shi, shi};
  m.moving = moving;
  m.x_lo = {xlo, xlo};
  m.x_hi = {xhi, xhi};
  m.x_closed = x_closed;
  m.r_lo = {-10, -10};
  m.r_hi = {10, 10};
  return m;
}

Tally run(int seeds, std::size_t modes, int grid, bool verbose) {
  Tally t;
  for (int seed = 1; seed <= seeds; ++seed)
    for (std::size_t n : {std::size_t{2}, std::size_t{3}}) {
      std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 7919 + n);
      const auto lib = random_library(rng, modes, n);
      measure(lib, t, rng, n == 2 ? grid : (grid * 2) / 3, verbose);
    }
  return t;
}

void report(const Tally& t, const char* what) {
  std::string classes;
  for (const auto& [c, count] : t.missed) classes += fmt::format(" [{}: {}]", c, count);
  MESSAGE(fmt::format("{}: {} pairs, {} true products, {} found ({:.1f} %), volume {:.1f} %, unsound {}, product where "
                      "the truth is not {}, {} point verdicts checked (truth: {} empty, {} not product); missed by class:{}",
                      what, t.pairs, t.true_products, t.products_found, 100.0 * t.products_found / std::max(1, t.true_products),
                      100.0 * t.found_share / std::max(1e-300, t.true_share), t.unsound, t.product_not_true, t.point_checks,
                      t.truth_empty, t.truth_not_product, classes));
}

}  // namespace

TEST_CASE("first-order oracle: cases worked by hand") {
  // Fixed S = [0, 1]², target [2, 3]², r = (5, 5), k = 1: every state passes [2, 3] (x from
  // a ∈ [0, 1] towards 5), at times ln((5 − a)/3) .. ln((5 − a)/2): a = 0 and a = 1 on the two
  // axes share t ∈ [ln(5/3), ln 2].
  const Mode from = one_axis_pair_mode(0, 1, false, -10, 10, true);
  const Mode to = one_axis_pair_mode(2, 3, false, -10, 10, true);
  CHECK(consistent_exact(from, to, {5, 5}, {0, 0}));
  // With r = (4, 4) as well: the latest entry over the states (a = 0: ln 2) comes before the
  // earliest exit (a = 1: ln 3). With one rate on both axes it always does.
  CHECK(consistent_exact(from, to, {4, 4}, {0, 0}));
  // Rates 1 and 2: axis 0 from a = 0 is in [2, 3] for t in [ln(5/3), ln(5/2)] = [0.51, 0.92];
  // axis 1 from a = 1, x = 5 - 4 e^{-2t}, for t in [ln(4/3)/2, ln(2)/2] = [0.14, 0.35]: they miss.
  Mode fast = from;
  fast.k = {1, 2};
  CHECK(!consistent_exact(fast, to, {5, 5}, {0, 0}));
  // The equilibrium inside the target: every trajectory enters and stays.
  CHECK(consistent_exact(from, to, {2.5, 2.5}, {0, 0}));
  // The equilibrium on the target's edge: states from below approach x = 2 and never reach it,
  // closed target or open.
  CHECK(!consistent_exact(from, to, {2, 2.5}, {0, 0}));
  Mode open_to = to;
  open_to.s_closed = false;
  CHECK(!consistent_exact(from, open_to, {2, 2.5}, {0, 0}));
  // From S = [2, 3] (fixed) towards r = 2 into the closed [2, 3]: inside at t = 0.
  const Mode inside = one_axis_pair_mode(2, 3, false, -10, 10, true);
  CHECK(consistent_exact(inside, to, {2, 2}, {0, 0}));
  CHECK(!consistent_exact(inside, open_to, {2.5, 2}, {0, 0}));  // x = 2 stays on the open edge
  CHECK(consistent_exact(inside, open_to, {2.5, 2.5}, {0, 0}));  // the edges move inside at once
}

TEST_CASE("first-order oracle: open ends and limits") {
  const Mode from = one_axis_pair_mode(0, 1, false, -10, 10, true);
  Mode to = one_axis_pair_mode(1, 3, false, -10, 10, true);
  // r = (2, 2): every state is in [1, 3] eventually and stays.
  CHECK(consistent_exact(from, to, {2, 2}, {0, 0}));
  // X_i = [0, 1] closed, r = (1, 1) (the equilibrium on X's closed edge): states stay in [0, 1];
  // target [1, 3]: only x = 1 is in it, never reached from a < 1.
  const Mode tight = one_axis_pair_mode(0, 1, false, 0, 1, true);
  CHECK(!consistent_exact(tight, to, {1, 1}, {0, 0}));
  // Target [0.5, 3] with X = [0, 1]: J = [0.5, 1]; from [0, 1] towards 1: consistent.
  to.s_lo = {0.5, 0.5};
  CHECK(consistent_exact(tight, to, {1, 1}, {0, 0}));
  // Open X = (0, 1) with S = [0, 1]: S is not inside X.
  const Mode open_x = one_axis_pair_mode(0, 1, false, 0, 1, false);
  CHECK(!consistent_exact(open_x, to, {0.75, 0.75}, {0, 0}));
}

TEST_CASE("first-order family: analyse_pair against the closed-form truth (unit)") {
  const bool verbose = std::getenv("SWITCHYARD_FAMILY_VERBOSE") != nullptr;
  const Tally t = run(3, 6, 18, verbose);
  report(t, "first-order family (3 seeds x 2-D, 3-D, 6 modes)");
  CHECK(t.unsound == 0);
  REQUIRE(t.true_products >= 50);
  // The floors achieved (docs/reach.md, "Completeness on first-order families"): 61 of 62 true
  // product pairs found, 96.3 % of their volume; one reported product whose truth is not one.
  CHECK(t.products_found >= 61);
  CHECK(t.found_share >= 0.962 * t.true_share);
  CHECK(t.product_not_true <= 1);
}

TEST_CASE("first-order family: the larger run" * doctest::test_suite("long")) {
  const bool verbose = std::getenv("SWITCHYARD_FAMILY_VERBOSE") != nullptr;
  const Tally t = run(10, 8, 18, verbose);
  report(t, "first-order family (10 seeds x 2-D, 3-D, 8 modes)");
  CHECK(t.unsound == 0);
  // The floors achieved: 288 of 289 true product pairs, 97.0 % of their volume.
  CHECK(t.products_found >= 288);
  CHECK(t.found_share >= 0.969 * t.true_share);
  CHECK(t.product_not_true <= 6);
}
