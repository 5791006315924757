// The helicopter-shaped modes of the paper's Section 5 table (tests/reach/paper_modes.hpp):
// verdicts and product shapes of all 16 ordered pairs, and Monte Carlo checks of Consistent
// verdicts with an independent integrator.
#include <doctest/doctest.h>

#include <iostream>

#include "paper_modes.hpp"

using namespace reach_test;

namespace {
struct Paper {
  std::vector<SetpointMode> modes{hover(), cruise(), ascend(), descend()};
  std::vector<ModeTube> tubes;
  Paper() {
    for (const auto& m : modes) tubes.push_back(mode_tube(m));
  }
};
const Paper& paper() {
  static const Paper p;
  return p;
}
}  // namespace

TEST_CASE("paper modes: the consistent pairs are exactly the paper's ten, with the right shapes") {
  const auto& P = paper();
  const char* names[] = {"q1", "q2", "q3", "q4"};
  int consistent_products = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const auto pa = analyse_pair(P.modes[static_cast<std::size_t>(i)], P.modes[static_cast<std::size_t>(j)],
                                   P.tubes[static_cast<std::size_t>(i)]);
      CAPTURE(names[i]);
      CAPTURE(names[j]);
      CAPTURE(pa.reason);
      const bool into_hover = j == 0 && i != 0;
      if (into_hover) {
        CHECK(pa.verdict == Consistency::NotConsistent);  // structural: positions are free
        CHECK(pa.shape == ProductShape::Empty);
        CHECK(pa.reason.find("free") != std::string::npos);
      } else if (i == 0 && (j == 2 || j == 3)) {
        CHECK(pa.verdict == Consistency::NotConsistent);  // hover drives v to 0, outside S_3, S_4
        CHECK(pa.shape == ProductShape::Empty);
      } else if (i == 0 && j == 0) {
        CHECK(pa.verdict == Consistency::Consistent);
        CHECK(pa.shape == ProductShape::NotProduct);  // R^11 = {|r - r'| small}
        CHECK(pa.witness.has_value());
      } else {
        CHECK(pa.verdict == Consistency::Consistent);
        CHECK(pa.shape == ProductShape::Product);
        if (pa.shape == ProductShape::Product) ++consistent_products;
        CHECK(pa.entry_lower <= pa.entry_upper);
      }
      if (i == 0 && j == 1) {  // R^12 = R_1 x R_2
        REQUIRE(pa.from_refs);
        CHECK(!pa.from_refs->is_bounded());
        CHECK(pa.to_refs->lower().isApprox(P.modes[1].references.lower()));
      }
    }
  CHECK(consistent_products == 10);  // exactly the paper's ten pairs
}

TEST_CASE("paper modes: the simulation references lie in the computed sets") {
  const auto& P = paper();
  // r_1 = (0,0) ∈ R_1^12, r_2 = (2,0) ∈ R_2^12 ∩ R_2^23, r_3 = (3,-1) ∈ R_3^23.
  const auto p12 = analyse_pair(P.modes[0], P.modes[1], P.tubes[0]);
  const auto p23 = analyse_pair(P.modes[1], P.modes[2], P.tubes[1]);
  REQUIRE(p12.shape == ProductShape::Product);
  REQUIRE(p23.shape == ProductShape::Product);
  CHECK(contains(*p12.from_refs, vec({0, 0})).holds());
  CHECK(contains(*p12.to_refs, vec({2, 0})).holds());
  CHECK(contains(*p23.from_refs, vec({2, 0})).holds());
  CHECK(contains(*p23.to_refs, vec({3, -1})).holds());
  // The box claim is checked pointwise too.
  const auto r = consistent_switch(P.modes[1], P.modes[2], vec({2, 0}), vec({3, -1}), P.tubes[1]);
  CHECK(r.verdict == Consistency::Consistent);
  CHECK(r.entry_upper <= p23.entry_upper + 1e-12);
}

TEST_CASE("paper modes: hover -> hover is NotProduct with a checked witness") {
  const auto& P = paper();
  const auto pa = analyse_pair(P.modes[0], P.modes[0], P.tubes[0]);
  REQUIRE(pa.shape == ProductShape::NotProduct);
  // Close setpoints are consistent, far ones are not (the equilibrium stays outside).
  CHECK(consistent_switch(P.modes[0], P.modes[0], vec({0, 0}), vec({1, -1}), P.tubes[0]).verdict ==
        Consistency::Consistent);
  const auto far = consistent_switch(P.modes[0], P.modes[0], vec({0, 0}), vec({10, 0}), P.tubes[0]);
  CHECK(far.verdict == Consistency::NotConsistent);
  REQUIRE(far.witness);
  CHECK((*far.witness)(0) == doctest::Approx(0.0));
}

namespace {
void monte_carlo_suite(int n) {
  const auto& P = paper();
  struct Case {
    int i, j;
    Eigen::VectorXd ri, rj;
  };
  const std::vector<Case> cases = {{0, 1, vec({0, 0}), vec({2, 0})},   {1, 2, vec({2, 0}), vec({3, -1})},
                                   {1, 1, vec({0, 0}), vec({1, 1})},   {2, 3, vec({3, 0}), vec({3, 2})},
                                   {3, 1, vec({2.5, 1}), vec({0, 0})}, {0, 0, vec({0, 0}), vec({1.5, -1})},
                                   {2, 1, vec({3, -1}), vec({0, 0})},  {2, 2, vec({3, -1}), vec({2.5, -2})}};
  int total = 0, bad = 0;
  for (const auto& c : cases) {
    const auto& from = P.modes[static_cast<std::size_t>(c.i)];
    const auto& to = P.modes[static_cast<std::size_t>(c.j)];
    const auto res = consistent_switch(from, to, c.ri, c.rj, P.tubes[static_cast<std::size_t>(c.i)]);
    CAPTURE(res.reason);
    REQUIRE(res.verdict == Consistency::Consistent);
    const auto t = monte_carlo(from, to, c.ri, c.rj, res, n, 100 + static_cast<std::uint64_t>(c.i * 4 + c.j));
    std::cout << "[monte carlo] " << from.name << " -> " << to.name << ": t* = " << res.entry_upper
              << " s, entry >= " << res.entry_lower << " s, samples " << t.samples << ", violations " << t.violations
              << ", latest first entry " << t.latest_first_entry << " s\n";
    CHECK(t.violations == 0);
    CHECK(t.samples >= n * 9 / 10);
    total += t.samples;
    bad += t.violations;
  }
  std::cout << "[monte carlo] total " << total << " samples, " << bad << " violations\n";
}
}  // namespace

TEST_CASE("paper modes: Monte Carlo of Consistent verdicts (short)") { monte_carlo_suite(150); }

TEST_SUITE("long") {
  TEST_CASE("paper modes: Monte Carlo of Consistent verdicts, 10^4 per verdict") { monte_carlo_suite(10000); }
}

TEST_CASE("a structural pair's table does not stand for the tube's X_i rows of later pairs") {
  // consistent_switch builds the table of (cruise, hover), structural (hover bounds positions that
  // cruise leaves free), which has no per-sample rows; a later pair from the same tube must build
  // its own X_i rows, and give what a fresh tube gives.
  const SetpointMode from = cruise(), into = hover(), next = ascend();
  const ModeTube used = mode_tube(from), fresh = mode_tube(from);
  auto inside = [](const Box& R) {  // a point of R (its boxes may be unbounded)
    Eigen::VectorXd r(R.dim());
    for (Eigen::Index l = 0; l < R.dim(); ++l) {
      const double lo = R.lower()(l), hi = R.upper()(l);
      r(l) = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : std::isfinite(lo) ? lo + 1.0 : std::isfinite(hi) ? hi - 1.0 : 0.0;
    }
    return r;
  };
  const Eigen::VectorXd rf = inside(from.references), rh = inside(into.references);
  CHECK(consistent_switch(from, into, rf, rh, used).verdict == Consistency::NotConsistent);
  const PairAnalysis a = analyse_pair(from, next, used), b = analyse_pair(from, next, fresh);
  CHECK(a.verdict == b.verdict);
  CHECK(a.shape == b.shape);
  REQUIRE(a.from_refs.has_value() == b.from_refs.has_value());
  if (a.from_refs) {
    CHECK(a.from_refs->lower() == b.from_refs->lower());
    CHECK(a.from_refs->upper() == b.from_refs->upper());
  }
  CHECK(a.entry_lower == b.entry_lower);
  CHECK(a.entry_upper == b.entry_upper);
}
