#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include <switchyard/helicopter/controller.hpp>
#include <switchyard/helicopter/plant.hpp>

using namespace switchyard;
using namespace switchyard::helicopter;

TEST_CASE("plant: the rotated thrust of (2.3) equals -(T/m)[sin(θ+a), cos(θ+a)] and matches the 6-state model") {
  const Parameters p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    State<double> x{u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), 48.0 + 10 * u(rng), 0.3 * u(rng)};
    const State<double> dx = plant(x, 0.0, 0.0, p);
    const auto d6 = plant6({x[0], x[1], x[2], x[3], x[4], x[5]}, x[THRUST], x[TILT], p);
    for (std::size_t i = 0; i < 6; ++i) CHECK(dx[i] == doctest::Approx(d6[i]).epsilon(1e-12));
  }
  // Hover trim is an equilibrium.
  const State<double> trim{0, 0, 0, 0, 0, 0, p.hover_thrust(), 0};
  const State<double> d = plant(trim, 0.0, 0.0, p);
  for (double v : d) CHECK(std::abs(v) < 1e-12);
  CHECK(p.pitch_gain() == doctest::Approx(145.1).epsilon(1e-3));
}

TEST_CASE("controller: the placed poles are the eigenvalues of the linearisation on the tracked coordinates") {
  for (ModeKind kind : kAllModes) {
    const Controller c = make_controller(kind);
    const auto A8 = linearisation(c);
    std::vector<Eigen::Index> tr = tracks_position(kind) ? std::vector<Eigen::Index>{0, 1, 2, 3, 4, 5, 6, 7}
                                                         : std::vector<Eigen::Index>{1, 3, 4, 5, 6, 7};
    const Eigen::Index n = static_cast<Eigen::Index>(tr.size());
    Eigen::MatrixXd A(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) A(i, j) = A8(tr[static_cast<std::size_t>(i)], tr[static_cast<std::size_t>(j)]);
    const Eigen::VectorXcd ev = A.eigenvalues();
    const auto want = design_poles(kind, c.design);
    REQUIRE(static_cast<Eigen::Index>(want.size()) == n);
    for (const auto& w : want) {
      double best = 1e9;
      for (Eigen::Index i = 0; i < n; ++i) best = std::min(best, std::abs(ev(i) - w));
      CHECK(best < 1e-4 * (1 + std::abs(w)));
    }
    // The error dynamics of the tracked coordinates do not depend on the reference (the free
    // positions of the velocity modes move with ṗ = r + e_v, which is why they are free).
    const State<double> e{0.3, -0.2, 0.1, 0.4, 0.05, -0.1, 1.5, 0.01};
    const State<double> f0 = c.error_dynamics(e);
    const auto xs = c.equilibrium({1.7, -0.9});
    State<double> x;
    for (std::size_t j = 0; j < kStateDim; ++j) x[j] = e[j] + xs(static_cast<Eigen::Index>(j));
    const State<double> f1 = c.closed_loop(x, {1.7, -0.9});
    for (Eigen::Index j : tr) {
      const std::size_t sj = static_cast<std::size_t>(j);
      CHECK(f1[sj] == doctest::Approx(f0[sj]).epsilon(1e-12));
    }
  }
}

TEST_CASE("controller: the nonlinear closed loop of hover settles from the edge of S_1 (Boost.Odeint)") {
  const Controller c = make_controller(ModeKind::Hover);
  // A vector state: with std::array, GCC 12 warns (a false positive) about odeint's internal
  // temporaries once the closed loop is inlined.
  using V = std::vector<double>;
  V x{-2.0 - 2.8, 2.8, 1.0 + 2.8, 2.8, 0.14, 0.0, c.params.hover_thrust() + 0.1, 0.1};
  auto rhs = [&](const V& s, V& ds, double) {
    State<double> y;
    std::copy(s.begin(), s.end(), y.begin());
    const State<double> d = c.closed_loop(y, {-2.0, 1.0});
    ds.assign(d.begin(), d.end());
  };
  double worst_theta = 0;
  boost::numeric::odeint::integrate_const(boost::numeric::odeint::runge_kutta4<V>(), rhs, x, 0.0, 80.0, 0.002,
                                          [&](const V& s, double) { worst_theta = std::max(worst_theta, std::abs(s[THETA])); });
  CHECK(x[PX] == doctest::Approx(-2.0).epsilon(1e-3));
  CHECK(x[PZ] == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(std::abs(x[VX]) < 1e-3);
  CHECK(std::abs(x[THRUST] - c.params.hover_thrust()) < 1e-2);
  CHECK(worst_theta < 1.0);
}
