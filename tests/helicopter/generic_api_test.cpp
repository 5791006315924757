// The helicopter's velocity modes through the generic API (model::nonlinear_regulator_mode):
// the plant and the linear control law written once, the fixed point the model module's.
// Measures how close the generic remainder bound comes to the helicopter's own (docs/modelling.md).

#include <doctest/doctest.h>

#include <switchyard/helicopter/modes.hpp>
#include <switchyard/model.hpp>
#include <switchyard/reach.hpp>

#include <algorithm>

namespace {

using namespace switchyard;
namespace h = switchyard::helicopter;
namespace sm = switchyard::model;

double largest(const std::vector<IntervalVector>& ws) {
  double m = 0;
  for (const auto& w : ws)
    for (Eigen::Index i = 0; i < w.size(); ++i) m = std::max({m, std::abs(w(i).lower()), std::abs(w(i).upper())});
  return m;
}

// The helicopter's mode `kind` from its plant (2.3)-(2.4) and its control law u = −K (x − x*(r)).
sm::NonlinearRegulator generic_mode(h::ModeKind kind) {
  const h::Controller c = h::make_controller(kind);
  reach::SetpointMode sets = h::paper_mode_without_remainder(kind, c);
  sets.dynamics = {};
  const Eigen::MatrixXd K = c.K;
  const Eigen::VectorXd off = sets.equilibrium_offset;
  const Eigen::MatrixXd map = sets.equilibrium_map;
  const h::Parameters p = c.params;
  const auto f = [p](const auto& x, const auto& u) { return h::plant(x, u[0], u[1], p); };
  const auto k = [K, off, map](const auto& x, const auto& r) {
    using S = std::decay_t<decltype(x[0])>;
    std::array<S, 2> u{S(0.0), S(0.0)};
    for (int j = 0; j < h::kStateDim; ++j) {
      if (K(0, j) == 0.0 && K(1, j) == 0.0) continue;  // free positions: no term at all
      S xs = S(off(j));
      for (int l = 0; l < 2; ++l)
        if (map(j, l) != 0.0) xs = xs + map(j, l) * r[static_cast<std::size_t>(l)];
      const S d = x[static_cast<std::size_t>(j)] - xs;
      if (K(0, j) != 0.0) u[0] = u[0] - K(0, j) * d;
      if (K(1, j) != 0.0) u[1] = u[1] - K(1, j) * d;
    }
    return u;
  };
  sm::FixedPointOptions o;
  o.piece_ends = h::RemainderOptions::default_piece_ends();
  o.tube = h::RemainderOptions::default_tube();
  o.max_iterations = 40;
  // The equilibrium map moves only velocities, on which the plant does not depend nonlinearly:
  // one sub-box of R_i suffices.
  return sm::nonlinear_regulator_mode<h::kStateDim, 2, 2>(f, k, sets, o, 1);
}

}  // namespace

// About 10 s (two helicopter modes built both ways): in the long suite.
TEST_SUITE("long") {
TEST_CASE("generic API: the helicopter's cruise and ascend modes prove their remainder, within 1% of the helicopter's own bound") {
  for (h::ModeKind kind : {h::ModeKind::Cruise, h::ModeKind::Ascend}) {
    CAPTURE(h::mode_name(kind));
    const sm::NonlinearRegulator g = generic_mode(kind);
    const h::HelicopterMode own = h::build_mode(kind);
    REQUIRE(g.remainder.proven);
    REQUIRE(own.fixed_point);
    // The same linearisation (both by forward-mode AD at the equilibrium).
    CHECK((g.mode.dynamics.A - own.mode.dynamics.A).cwiseAbs().maxCoeff() == 0.0);
    const double a = largest(g.remainder.remainders), b = largest(own.remainders);
    MESSAGE(h::mode_name(kind) << ": largest |w| generic " << a << ", helicopter's own " << b << " (ratio " << a / b
                               << "), generic iterations " << g.remainder.iterations);
    CHECK(a <= 1.01 * b);
  }
}
}  // TEST_SUITE("long")
