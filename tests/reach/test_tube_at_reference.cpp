// state_set_at / segment_set_at: the tube for one reference. At the tube's reference origin
// the map adds nothing; elsewhere the sets contain the tracked states of simulated runs
// (reach::simulate, an integrator independent of the tube) from the corners of S_i(r).
#include <doctest/doctest.h>

#include <switchyard/reach/tube_at_reference.hpp>

#include <cmath>

#include "paper_modes.hpp"

using namespace reach_test;

TEST_CASE("state_set_at: at r0 the point set itself; bad inputs throw") {
  const SetpointMode m = cruise();
  const ModeTube t = mode_tube(m);
  const Zonotope z = state_set_at(t, 3, t.reference_origin);
  CHECK(z.center() == t.point_set(3).center());
  CHECK(z.generators() == t.point_set(3).generators());
  CHECK_THROWS_AS(state_set_at(t, t.size(), t.reference_origin), std::invalid_argument);
  CHECK_THROWS_AS(segment_set_at(t, t.size() - 1, t.reference_origin), std::invalid_argument);
  CHECK_THROWS_AS(state_set_at(t, 0, Eigen::VectorXd::Zero(t.m + 1)), std::invalid_argument);
}

TEST_CASE("segment_set_at contains simulated runs from S_i(r) (w = 0)") {
  const SetpointMode m = cruise();
  const ModeTube t = mode_tube(m);
  const Eigen::VectorXd r = m.references.lower() + 0.3 * (m.references.upper() - m.references.lower());
  const Eigen::VectorXd xs = m.equilibrium(r);
  // Start at the centre of S_cruise (fixed set) and at a point near its corner.
  for (double f : {0.0, 0.9}) {
    Eigen::VectorXd x0 = xs;
    for (const auto& b : m.initial_base.blocks()) {
      // A box block: towards its upper corner; a ball block: along the diagonal, inside.
      Eigen::VectorXd c, rad;
      if (const auto* box = std::get_if<Box>(&b.set)) {
        c = box->center();
        rad = box->radius();
      } else {
        const Ball& ball = std::get<Ball>(b.set);
        c = ball.center();
        rad = Eigen::VectorXd::Constant(ball.dim(), ball.radius() / std::sqrt(static_cast<double>(ball.dim())));
      }
      for (std::size_t k = 0; k < b.coords.size(); ++k) {
        const auto K = static_cast<Eigen::Index>(k);
        x0(b.coords[k]) = c(K) + f * rad(K) + m.initial_shift.row(b.coords[k]).dot(r);
      }
    }
    Stage st;
    st.mode = m.name;
    st.timed_field = error_dynamics_field(m.dynamics.A, m.dynamics.B, m.tracked, xs);
    st.max_duration = 5.0;
    SimulationOptions so;
    so.output_step = t.options.step;
    const SimulationResult run = simulate({st}, x0, so);
    for (std::size_t k = 0; k + 1 < t.size() && k < run.times.size(); k += 5) {
      const Zonotope z = segment_set_at(t, k, r);
      Eigen::VectorXd xt(static_cast<Eigen::Index>(m.tracked.size()));
      for (std::size_t i = 0; i < m.tracked.size(); ++i) xt(static_cast<Eigen::Index>(i)) = run.states[k](m.tracked[i]);
      CAPTURE(k);
      CHECK(contains(z, xt).verdict != Verdict::NotContained);
    }
  }
}
