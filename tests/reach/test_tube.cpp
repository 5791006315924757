#include <doctest/doctest.h>

#include <iostream>

#include "paper_modes.hpp"

using namespace reach_test;

TEST_CASE("tube encloses sampled trajectories at samples and between them (independent integrator)") {
  const SetpointMode m = hover(0.05, 0.01);
  TubeOptions opt;
  opt.step = 0.1;
  opt.horizon = 8.0;
  const ModeTube tube = mode_tube(m, opt);
  REQUIRE(tube.size() == 81);
  std::mt19937_64 rng(3);
  int checks = 0, outside = 0;
  for (int s = 0; s < 60; ++s) {
    const Eigen::VectorXd r = vec({std::uniform_real_distribution<double>(-50, 50)(rng), 3.0});
    const Eigen::VectorXd x0 = sample_initial(m, r, rng, 0.5);
    if (!in_initial(m, r, x0)) continue;
    auto field = error_dynamics_field(m.dynamics.A, m.dynamics.B, m.tracked, m.equilibrium(r),
                                      random_disturbance(m, 77 + static_cast<std::uint64_t>(s), 0.23));
    Stage st{.mode = "hover", .field = {}, .timed_field = field, .enter_next = {}, .constraint = {}, .max_duration = 7.9};
    SimulationOptions so;
    so.output_step = 0.025;  // four points per segment
    const auto run = simulate({st}, x0, so);
    for (std::size_t q = 0; q < run.times.size(); ++q) {
      const double t = run.times[q];
      const auto seg = static_cast<std::size_t>(std::floor(t / opt.step + 1e-9));
      if (seg + 1 >= tube.size()) continue;
      // x_T(t) − M r ∈ segment set (the map is an interval matrix: use its midpoint and
      // widen by its radius times |r|).
      const MatrixEnclosure M = tube.segment_map(seg);
      const Zonotope Z = tube.segment_set(seg);
      Eigen::VectorXd y(tube.k);
      for (Eigen::Index a = 0; a < tube.k; ++a) y(a) = run.states[q](tube.tracked[static_cast<std::size_t>(a)]);
      const Eigen::VectorXd dr = r - tube.reference_origin;  // the maps act on r − r0
      y -= M.mid * dr;
      const Box hull = interval_hull(Z);
      const Eigen::VectorXd slack = M.rad * dr.cwiseAbs() + Eigen::VectorXd::Constant(tube.k, 1e-9);
      const bool in = ((y.array() >= hull.lower().array() - slack.array()) &&
                       (y.array() <= hull.upper().array() + slack.array())).all();
      // The zonotope itself (tighter than its hull): via support functions in random directions.
      bool in_z = true;
      for (int d = 0; d < 8 && in; ++d) {
        Eigen::VectorXd dir = Eigen::VectorXd::NullaryExpr(tube.k, [&]() { return std::normal_distribution<double>()(rng); });
        if (dir.dot(y) > support(Z, dir) + slack.dot(dir.cwiseAbs()) + 1e-9) in_z = false;
      }
      ++checks;
      if (!in || !in_z) ++outside;
    }
  }
  std::cout << "[tube] " << checks << " trajectory points checked against segment enclosures, " << outside
            << " outside\n";
  CHECK(checks > 1000);
  CHECK(outside == 0);
  // Order bound.
  for (std::size_t q = 0; q < tube.size(); ++q) CHECK(tube.point_set(q).order() <= opt.max_order + 1e-12);
}

TEST_CASE("tube: shrinking disturbance pieces shrink the ultimate bound; convergence stops the tube") {
  SetpointMode big = cruise(), small = cruise();
  const double inf = std::numeric_limits<double>::infinity();
  big.dynamics.disturbance = {DisturbancePiece{inf, Zonotope(Eigen::VectorXd::Zero(2), 0.05 * Eigen::MatrixXd::Identity(2, 2))}};
  small.dynamics.disturbance = {DisturbancePiece{3.0, Zonotope(Eigen::VectorXd::Zero(2), 0.05 * Eigen::MatrixXd::Identity(2, 2))},
                                DisturbancePiece{inf, Zonotope(Eigen::VectorXd::Zero(2), 0.005 * Eigen::MatrixXd::Identity(2, 2))}};
  const ModeTube tb = mode_tube(big), ts = mode_tube(small);
  CHECK(tb.converged);
  CHECK(ts.converged);
  CHECK(tb.times.back() < 200.0);
  // Ultimate bound on v_x: about |w|/1 = 0.05 (big) vs 0.005 (small), plus the coupling.
  const double ub = interval_hull(tb.disturbance_set(tb.size() - 1)).upper()(0);
  const double us = interval_hull(ts.disturbance_set(ts.size() - 1)).upper()(0);
  CHECK(ub >= 0.05 * (1 - std::exp(-tb.times.back())) - 1e-9);  // sound: at least the true bound
  CHECK(ub <= 0.08);
  CHECK(us < 0.2 * ub);
  // Not converged when asked not to stop.
  TubeOptions o;
  o.stop_when_converged = false;
  o.horizon = 5;
  const ModeTube tn = mode_tube(small, o);
  CHECK_FALSE(tn.converged);
  CHECK(tn.size() == 101);
}
