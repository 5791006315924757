// The per-pair table: the shared axis path (AxisSamples, one rounding guard) must give the same
// rows, bit for bit, as the general per-sample path that builds Z(t_k) and the segment sets.
#include <doctest/doctest.h>

#include <random>

#include "../../reach/src/pair_table.hpp"
#include "../../reach/src/set_stream.hpp"
#include "helpers.hpp"

using namespace reach_test;

namespace {

// A coupled 3-D mode with 2-D references: S_i moving with r (shift) or fixed, box constraints,
// a disturbance that changes once.
SetpointMode coupled_mode(const char* name, std::uint64_t seed, bool moving, Box refs) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  Eigen::MatrixXd A = -0.7 * Eigen::MatrixXd::Identity(3, 3);
  for (Eigen::Index i = 0; i < 3; ++i)
    for (Eigen::Index j = 0; j < 3; ++j)
      if (i != j) A(i, j) = u(gen);
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(3, 2);
  E(0, 0) = 1.0;
  E(1, 1) = 1.0;
  const double inf = std::numeric_limits<double>::infinity();
  SetpointMode m{.name = name,
                 .state_names = {"a", "b", "c"},
                 .references = std::move(refs),
                 .equilibrium_offset = vec({0.0, 0.0, 0.5}),
                 .equilibrium_map = E,
                 .tracked = {0, 1, 2},
                 .dynamics = {A, Eigen::MatrixXd::Identity(3, 3),
                              {DisturbancePiece{2.0, Zonotope(Eigen::VectorXd::Zero(3), 0.02 * Eigen::MatrixXd::Identity(3, 3))},
                               DisturbancePiece{inf, Zonotope(Eigen::VectorXd::Zero(3), 0.005 * Eigen::MatrixXd::Identity(3, 3))}}},
                 .initial_base = ProductSet(3),
                 .initial_shift = moving ? E : Eigen::MatrixXd::Zero(3, 2),
                 .constraints = ProductSet(3)};
  if (moving) {
    m.initial_base.add({0, 1}, Box(vec({-0.8, -0.6}), vec({0.8, 0.6}), Boundary::Open));
  } else {
    m.initial_base.add({0}, Box(vec({-2.0}), vec({2.0}), Boundary::Open));
    m.initial_base.add({1}, Box(vec({-1.5}), vec({1.0}), Boundary::Closed));
  }
  m.initial_base.add({2}, Box(vec({0.1}), vec({0.9}), Boundary::Open));
  m.constraints.add({0, 1, 2}, Box(vec({-6.0, -6.0, -3.0}), vec({6.0, 6.0, 4.0}), Boundary::Open));
  return m;
}

void check_same(const reach::detail::LinearRows& a, const reach::detail::LinearRows& b) {
  REQUIRE(a.coef.rows() == b.coef.rows());
  REQUIRE(a.coef.cols() == b.coef.cols());
  CHECK(a.coef == b.coef);
  CHECK(a.rhs == b.rhs);
  CHECK(a.strict == b.strict);
  CHECK(a.ri_origin == b.ri_origin);
}

// The same target rows reading the same numbers of the tube (their direction rows may be
// distinct objects: the general path does not share them).
void check_same(const reach::detail::SampledRows& a, const reach::detail::SampledRows& b) {
  REQUIRE(a.rows() == b.rows());
  CHECK(a.target == b.target);
  CHECK(a.b == b.b);
  CHECK(a.strict == b.strict);
  CHECK(a.ri_origin == b.ri_origin);
  for (std::size_t q = 0; q < a.dirs.size(); ++q) {
    CAPTURE(q);
    CHECK(a.dirs[q]->mi == b.dirs[q]->mi);
    CHECK(a.dirs[q]->coef == b.dirs[q]->coef);
  }
}

}  // namespace

TEST_CASE("pair table: the shared axis path gives the general path's rows bit for bit") {
  const SetpointMode fixed = coupled_mode("fixed", 1, false, Box(vec({-1.0, -1.0}), vec({1.0, 1.0})));
  const SetpointMode moving = coupled_mode("moving", 2, true, Box(vec({-2.0, -0.5}), vec({2.0, 1.5})));
  TubeOptions o;
  o.step = 0.05;
  o.horizon = 30.0;
  for (const SetpointMode* from : {&fixed, &moving})
    for (const SetpointMode* to : {&fixed, &moving}) {
      CAPTURE(from->name);
      CAPTURE(to->name);
      const ModeTube tube = mode_tube(*from, o);
      REQUIRE(tube.size() > 20);
      const auto general = reach::detail::build_pair_table(*from, *to, tube, false);
      CHECK(tube.cache->axis == nullptr);  // the general path did not build the shared samples
      const auto axis = reach::detail::build_pair_table(*from, *to, tube, true);
      CHECK(tube.cache->axis != nullptr);  // ... and the axis path did
      REQUIRE(general->samples == axis->samples);
      CHECK(general->n_in == axis->n_in);
      CHECK(general->n_x == axis->n_x);
      CHECK(general->n_out == axis->n_out);
      CHECK(general->time_ok == axis->time_ok);
      check_same(general->in, axis->in);
      check_same(general->x->rows, axis->x->rows);
      check_same(general->out, axis->out);
    }
}

TEST_CASE("SetStream gives the tube's point and segment sets bit for bit") {
  // Box initial sets (one non-zero entry per generator of Y0: SetStream's column products) and a
  // ball (a polygon whose generators have two: the general product).
  const SetpointMode fixed = coupled_mode("fixed", 1, false, Box(vec({-1.0, -1.0}), vec({1.0, 1.0})));
  const SetpointMode moving = coupled_mode("moving", 2, true, Box(vec({-2.0, -0.5}), vec({2.0, 1.5})));
  SetpointMode round = coupled_mode("round", 3, false, Box(vec({-1.0, -1.0}), vec({1.0, 1.0})));
  round.initial_base = ProductSet(3);
  round.initial_base.add({0, 1}, Ball(vec({0.2, -0.1}), 0.7, Boundary::Open));
  round.initial_base.add({2}, Box(vec({0.1}), vec({0.9}), Boundary::Open));
  TubeOptions o;
  o.step = 0.05;
  o.horizon = 10.0;
  for (const SetpointMode* m : {&fixed, &moving, static_cast<const SetpointMode*>(&round)}) {
    CAPTURE(m->name);
    const ModeTube tube = mode_tube(*m, o);
    REQUIRE(tube.size() > 20);
    reach::detail::SetStream points(tube, false), segments(tube, true);
    for (std::size_t s = 0; s < tube.size(); ++s) {
      CAPTURE(s);
      const Zonotope expect = tube.point_set(s);
      const Zonotope& got = points.at(s);
      CHECK(got.center() == expect.center());
      CHECK(got.generators() == expect.generators());
      if (s + 1 < tube.size()) {
        const Zonotope e2 = tube.segment_set(s);
        const Zonotope& g2 = segments.at(s);
        CHECK(g2.center() == e2.center());
        CHECK(g2.generators() == e2.generators());
      }
    }
    CHECK_THROWS_AS(points.at(tube.size()), std::out_of_range);
    CHECK_THROWS_AS(segments.at(tube.size() - 1), std::out_of_range);
  }
}
