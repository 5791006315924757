// The growth of a proven R^ij box (reach/src/box_growth.cpp): the box does not depend on the
// order of the reference coordinates, it is proven by the exact box test, and it lies inside
// the closed-form set of consistent pairs.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>

#include "helpers.hpp"

using namespace reach_test;

namespace {

// e' = -e in 2-D, x* = r, S_i(r) = r + [-0.05, 0.05]², R_i = [0, 4]², no disturbance: the tube
// shrinks to the point r, so (r_i, r_j) is consistent exactly when r_i lies in the interior of
// the fixed target S_j = {p < 2.12, q < 2.08, p + q < 4.15} shrunk by the initial box at some
// finite time: r_1 < 2.12, r_2 < 2.08, r_1 + r_2 < 4.15 (and the lower sides, far away). The
// largest box [0, a] x [0, b] in it has a = b = 2.075.
SetpointMode from_mode(bool swapped) {
  SetpointMode m{.name = "from",
                 .state_names = {"p", "q"},
                 .references = Box(vec({0, 0}), vec({4, 4})),
                 .equilibrium_offset = vec({0, 0}),
                 .equilibrium_map = Eigen::MatrixXd::Identity(2, 2),
                 .tracked = {0, 1},
                 .dynamics = {-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 1), {}},
                 .initial_base = ProductSet(2),
                 .initial_shift = Eigen::MatrixXd::Identity(2, 2),
                 .constraints = ProductSet(2)};
  m.initial_base.add({0, 1}, Box(vec({-0.05, -0.05}), vec({0.05, 0.05}), Boundary::Open));
  m.constraints.add({0, 1}, Box(vec({-10, -10}), vec({10, 10}), Boundary::Open));
  if (swapped) {
    // r' = (r_2, r_1): the same modes with the reference coordinates in the other order.
    m.equilibrium_map.col(0).swap(m.equilibrium_map.col(1));
    m.initial_shift.col(0).swap(m.initial_shift.col(1));
  }
  return m;
}

SetpointMode to_mode() {
  Eigen::MatrixXd H(5, 2);
  H << 1, 0, 0, 1, 1, 1, -1, 0, 0, -1;
  SetpointMode m{.name = "to",
                 .state_names = {"p", "q"},
                 .references = Box(vec({0}), vec({1})),
                 .equilibrium_offset = vec({0, 0}),
                 .equilibrium_map = Eigen::MatrixXd::Constant(2, 1, 1.0),
                 .tracked = {0, 1},
                 .dynamics = {-Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(2, 1), {}},
                 .initial_base = ProductSet(2),
                 .initial_shift = Eigen::MatrixXd::Zero(2, 1),
                 .constraints = ProductSet(2)};
  m.initial_base.add({0, 1}, HPolytope(H, vec({2.12, 2.08, 4.15, 1, 1}), Boundary::Open));
  m.constraints.add({0, 1}, Box(vec({-10, -10}), vec({10, 10}), Boundary::Open));
  return m;
}

}  // namespace

TEST_CASE("R^ij box growth: independent of the order of the reference coordinates, proven, inside the closed form") {
  TubeOptions topt;
  topt.step = 0.01;
  topt.horizon = 30;
  const SetpointMode to = to_mode();
  // A coarse grid (0, 2, 4 per axis): the hull of the consistent grid pairs is [0, 2]², and the
  // faces have room to trade against each other along r_1 + r_2 < 4.15. Pushing r_1 first gives
  // [0, 2.12] x [0, 2.03], r_2 first [0, 2.07] x [0, 2.08].
  for (int grid : {3, 9, 41}) {
    CAPTURE(grid);
    PairOptions po;
    po.grid_points = grid;
    Eigen::VectorXd lo[2], hi[2];
    for (int swapped = 0; swapped < 2; ++swapped) {
      const SetpointMode from = from_mode(swapped == 1);
      const ModeTube tube = mode_tube(from, topt);
      const PairAnalysis pa = analyse_pair(from, to, tube, po);
      REQUIRE(pa.shape == ProductShape::Product);
      REQUIRE(pa.from_refs);
      REQUIRE(pa.to_refs);
      // Just beyond the upper faces the pair is still consistent (the closed form): not proven
      // maximal, and the reason says so.
      CHECK(pa.reason.find("largest found") != std::string::npos);
      CHECK(pa.reason.find("maximal:") == std::string::npos);
      // Sound: the exact box test proves it, and it lies inside the closed form.
      CHECK(check_product_box(from, to, tube, *pa.from_refs, *pa.to_refs).consistent);
      lo[swapped] = pa.from_refs->lower();
      hi[swapped] = pa.from_refs->upper();
      if (swapped) {
        std::swap(lo[1](0), lo[1](1));
        std::swap(hi[1](0), hi[1](1));
      }
      CHECK(hi[swapped](0) < 2.12);
      CHECK(hi[swapped](1) < 2.08);
      CHECK(hi[swapped](0) + hi[swapped](1) < 4.15);
      // Every pair of the box the per-point test decides is consistent (corners, random points).
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> U(0.0, 1.0);
      for (int q = 0; q < 20; ++q) {
        Eigen::VectorXd r = pa.from_refs->lower();
        for (Eigen::Index l = 0; l < 2; ++l)
          r(l) += (q < 4 ? ((q >> l) & 1) : U(rng)) * (pa.from_refs->upper()(l) - pa.from_refs->lower()(l));
        CHECK(consistent_switch(from, to, r, vec({U(rng)}), tube).verdict == Consistency::Consistent);
      }
      // Close to the largest box [0, 2.075]²: area within 1 % (and the lower faces on R_i's).
      CHECK(lo[swapped](0) == 0.0);
      CHECK(lo[swapped](1) == 0.0);
      CHECK(hi[swapped](0) * hi[swapped](1) >= 0.99 * 2.075 * 2.075);
      CHECK(pa.to_refs->lower()(0) == 0.0);
      CHECK(pa.to_refs->upper()(0) == 1.0);
    }
    // The same box after the permutation (up to the faces' tolerance and rounding).
    for (Eigen::Index l = 0; l < 2; ++l) {
      CHECK(lo[1](l) == doctest::Approx(lo[0](l)).epsilon(1e-6));
      CHECK(hi[1](l) == doctest::Approx(hi[0](l)).epsilon(1e-6));
    }
  }
}
