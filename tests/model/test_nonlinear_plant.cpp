// nonlinear_regulator_mode on a pendulum: the remainder bound against sampling of the true
// remainder, the regions against simulation of the true closed loop, and the save to TOML.

#include <doctest/doctest.h>

#include <switchyard/graph/library.hpp>
#include <switchyard/model.hpp>

#include <algorithm>
#include <array>
#include <random>

namespace {

using namespace switchyard;
namespace sm = switchyard::model;
namespace sr = switchyard::reach;
namespace ad = switchyard::model::ad;

// θ'' = −a sin θ − c θ' + u, held at θ = r by u = a sin r − K0 (θ − r) − K1 θ'.
constexpr double kA = 4.0, kC = 0.5, kK0 = 5.0, kK1 = 3.5;
const auto pendulum = [](const auto& x, const auto& u) {
  using S = std::decay_t<decltype(x[0])>;
  return std::array<S, 2>{x[1], -(kA * ad::sin(x[0])) - kC * x[1] + u[0]};
};
const auto holder = [](const auto& x, const auto& r) {
  using S = std::decay_t<decltype(x[0])>;
  return std::array<S, 1>{S(kA * ad::sin(r[0])) - kK0 * (x[0] - r[0]) - kK1 * x[1]};
};

sr::SetpointMode pendulum_sets(double radius) {
  sr::SetpointMode m{.name = "hold",
                     .state_names = {"theta", "omega"},
                     .references = Box(Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5)),
                     .equilibrium_offset = Eigen::VectorXd::Zero(2),
                     .equilibrium_map = (Eigen::MatrixXd(2, 1) << 1, 0).finished(),
                     .tracked = {0, 1},
                     .dynamics = {},
                     .initial_base = ProductSet(2),
                     .initial_shift = (Eigen::MatrixXd(2, 1) << 1, 0).finished(),
                     .constraints = ProductSet(2)};
  m.initial_base.add({0, 1}, Ball(Eigen::Vector2d::Zero(), radius, Boundary::Open));
  m.constraints.add({1}, Box(Eigen::VectorXd::Constant(1, -3.0), Eigen::VectorXd::Constant(1, 3.0), Boundary::Open));
  return m;
}

sm::FixedPointOptions options() {
  sm::FixedPointOptions o;
  o.piece_ends = {0.25, 0.5, 1.0, 2.0, 4.0, 8.0};
  o.tube.step = 0.01;
  o.tube.horizon = 20.0;
  return o;
}

std::array<double, 2> rhs(const std::array<double, 2>& x, double r) { return pendulum(x, holder(x, std::array<double, 1>{r})); }

}  // namespace

TEST_CASE("nonlinear_regulator_mode: the pendulum's Jacobian by AD, a proven remainder, and no sampled true remainder outside the bound") {
  const sm::NonlinearRegulator reg = sm::nonlinear_regulator_mode<2, 1, 1>(pendulum, holder, pendulum_sets(0.2), options());
  // A = [[0, 1], [−a cos 0 − K0, −c − K1]] at r0 = 0.
  CHECK(reg.jacobian(0, 0) == 0.0);
  CHECK(reg.jacobian(0, 1) == 1.0);
  CHECK(reg.jacobian(1, 0) == -(kA + kK0));
  CHECK(reg.jacobian(1, 1) == -(kC + kK1));
  CHECK(reg.hurwitz.proven());
  REQUIRE(reg.remainder.proven);
  CHECK(reg.remainder.rows == std::vector<Eigen::Index>{1});  // θ' = ω is linear
  CHECK(reg.mode.dynamics.B.cols() == 1);
  MESSAGE(reg.report);

  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Eigen::Matrix2d A = reg.mode.dynamics.A;
  std::size_t samples = 0;
  for (std::size_t q = 0; q < reg.remainder.regions.size(); ++q) {
    const IntervalVector& om = reg.remainder.regions[q];
    const Interval& w = reg.remainder.remainders[q](0);
    double worst = 0;
    for (int s = 0; s < 20000; ++s) {
      auto pick = [&](const Interval& x) {
        const double t = s % 4 == 0 ? (U(rng) < 0.5 ? 0.0 : 1.0) : U(rng);  // a quarter on the faces
        return x.lower() + t * (x.upper() - x.lower());
      };
      const double e0 = pick(om(0)), e1 = pick(om(1)), r = -0.5 + U(rng);
      const std::array<double, 2> F = rhs({r + e0, e1}, r);
      const double g = F[1] - (A(1, 0) * e0 + A(1, 1) * e1);
      // The double evaluation of g itself rounds (a few 1e-16 for these magnitudes).
      CHECK(g >= w.lower() - 1e-13);
      CHECK(g <= w.upper() + 1e-13);
      worst = std::max(worst, std::abs(g));
      ++samples;
    }
    const double bound = std::max(std::abs(w.lower()), std::abs(w.upper()));
    MESSAGE("piece " << q << ": largest sampled |g| " << worst << ", bound " << bound << ", tightness " << worst / bound);
    CHECK(worst / bound > 0.05);  // not vacuous: the bound is within a factor 20 of what is sampled
  }
  CHECK(samples == 140000);
}

TEST_CASE("nonlinear_regulator_mode: simulated true pendulum trajectories from S(r) stay in the regions the bound was computed on") {
  const sm::NonlinearRegulator reg = sm::nonlinear_regulator_mode<2, 1, 1>(pendulum, holder, pendulum_sets(0.2), options());
  REQUIRE(reg.remainder.proven);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  const auto& ends = reg.remainder.piece_ends;
  int runs = 0;
  for (; runs < 300; ++runs) {
    const double r = -0.5 + U(rng);
    double a = N(rng), b = N(rng);
    const double nrm = std::hypot(a, b);
    const double rad = 0.2 * (runs % 3 == 0 ? 0.999999 : std::sqrt(U(rng)));
    std::array<double, 2> x{r + rad * a / nrm, rad * b / nrm};
    const double h = 0.002;
    std::size_t q = 0;
    for (double t = 0; t < reg.remainder.verified_until; t += h) {
      while (t >= ends[q]) ++q;
      const IntervalVector& om = reg.remainder.regions[q];
      const double e0 = x[0] - r, e1 = x[1];
      REQUIRE(e0 > om(0).lower());
      REQUIRE(e0 < om(0).upper());
      REQUIRE(e1 > om(1).lower());
      REQUIRE(e1 < om(1).upper());
      // RK4
      auto add = [](const std::array<double, 2>& p, const std::array<double, 2>& d, double s) {
        return std::array<double, 2>{p[0] + s * d[0], p[1] + s * d[1]};
      };
      const auto k1 = rhs(x, r), k2 = rhs(add(x, k1, h / 2), r), k3 = rhs(add(x, k2, h / 2), r), k4 = rhs(add(x, k3, h), r);
      for (int i = 0; i < 2; ++i) x[static_cast<std::size_t>(i)] += h / 6 * (k1[static_cast<std::size_t>(i)] + 2 * k2[static_cast<std::size_t>(i)] + 2 * k3[static_cast<std::size_t>(i)] + k4[static_cast<std::size_t>(i)]);
    }
  }
  CHECK(runs == 300);
}

TEST_CASE("nonlinear_regulator_mode: the mode saves to TOML and loads back the same") {
  const sm::NonlinearRegulator reg = sm::nonlinear_regulator_mode<2, 1, 1>(pendulum, holder, pendulum_sets(0.2), options());
  graph::ModeLibrary lib;
  lib.name = "pendulum";
  lib.states = {"theta", "omega"};
  lib.analysis.tube = options().tube;
  lib.modes = {reg.mode};
  const std::string text = graph::library_to_toml(lib);
  const graph::ModeLibrary back = graph::load_library_from_string(text, "pendulum.toml");
  CHECK(graph::library_to_toml(back) == text);
  CHECK(back.modes[0].dynamics.disturbance.size() == reg.mode.dynamics.disturbance.size());
}

TEST_CASE("nonlinear_regulator_mode: failures name what is wrong") {
  auto field_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const sm::PlantError& e) {
      return e.field() + ": " + e.message();
    }
    return "no error";
  };
  // A gain that does not stabilise the linearisation.
  const auto weak = [](const auto& x, const auto& r) {
    using S = std::decay_t<decltype(x[0])>;
    return std::array<S, 1>{S(kA * ad::sin(r[0])) + 6.0 * (x[0] - r[0])};
  };
  CHECK(field_of([&] { (void)sm::nonlinear_regulator_mode<2, 1, 1>(pendulum, weak, pendulum_sets(0.2), options()); }).rfind("K: ", 0) == 0);
  // An unbounded reference box.
  sr::SetpointMode open = pendulum_sets(0.2);
  open.references = Box::unbounded(1);
  CHECK(field_of([&] { (void)sm::nonlinear_regulator_mode<2, 1, 1>(pendulum, holder, open, options()); }).rfind("mode: ", 0) == 0);
  // x' = x^3 + u under u = -2 (x - r) - r^3: the remainder 3 r^2 e + 3 r e^2 + e^3 outgrows the
  // linear decay -2 e for large errors. From |e| < 0.2 the fixed point holds; from |e| < 1.5 it
  // fails and says what grew. (The pendulum's remainder is bounded, sin being bounded: it holds
  // even from a ball of radius 2.5.)
  const auto cubic = [](const auto& x, const auto& u) {
    using S = std::decay_t<decltype(x[0])>;
    return std::array<S, 1>{x[0] * x[0] * x[0] + u[0]};
  };
  const auto cubic_holder = [](const auto& x, const auto& r) {
    using S = std::decay_t<decltype(x[0])>;
    return std::array<S, 1>{S(-(r[0] * r[0] * r[0])) - 2.0 * (x[0] - r[0])};
  };
  auto cubic_sets = [](double radius) {
    sr::SetpointMode m{.name = "cubic",
                       .state_names = {"x"},
                       .references = Box(Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5)),
                       .equilibrium_offset = Eigen::VectorXd::Zero(1),
                       .equilibrium_map = Eigen::MatrixXd::Identity(1, 1),
                       .tracked = {0},
                       .dynamics = {},
                       .initial_base = ProductSet(1),
                       .initial_shift = Eigen::MatrixXd::Identity(1, 1),
                       .constraints = ProductSet(1)};
    m.initial_base.add({0}, Box(Eigen::VectorXd::Constant(1, -radius), Eigen::VectorXd::Constant(1, radius), Boundary::Open));
    return m;
  };
  CHECK(sm::nonlinear_regulator_mode<1, 1, 1>(cubic, cubic_holder, cubic_sets(0.2), options()).remainder.proven);
  const std::string big = field_of([&] { (void)sm::nonlinear_regulator_mode<1, 1, 1>(cubic, cubic_holder, cubic_sets(1.5), options()); });
  MESSAGE(big);
  CHECK(big.rfind("plant: NO remainder fixed point", 0) == 0);
  CHECK(big.find("the remainder of the row of x on the piece") != std::string::npos);
  CHECK(big.find("the error x on the piece") != std::string::npos);
}

TEST_CASE("nonlinear_regulator_mode: a free coordinate (the position of a velocity mode) enters as the whole line; feeding it back fails clearly") {
  // p' = v, v' = −0.1 v² + u (quadratic drag), held at v = r by u = 0.1 r² − 2 (v − r).
  const auto drag = [](const auto& x, const auto& u) {
    using S = std::decay_t<decltype(x[0])>;
    return std::array<S, 2>{x[1], -(0.1 * (x[1] * x[1])) + u[0]};
  };
  const auto cruise = [](const auto& x, const auto& r) {
    using S = std::decay_t<decltype(x[0])>;
    return std::array<S, 1>{S(0.1 * (r[0] * r[0])) - 2.0 * (x[1] - r[0])};
  };
  sr::SetpointMode m{.name = "cruise",
                     .state_names = {"p", "v"},
                     .references = Box(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 3.0)),
                     .equilibrium_offset = Eigen::VectorXd::Zero(2),
                     .equilibrium_map = (Eigen::MatrixXd(2, 1) << 0, 1).finished(),
                     .tracked = {1},
                     .dynamics = {},
                     .initial_base = ProductSet(2),
                     .initial_shift = (Eigen::MatrixXd(2, 1) << 0, 1).finished(),
                     .constraints = ProductSet(2)};
  m.initial_base.add({1}, Box(Eigen::VectorXd::Constant(1, -0.3), Eigen::VectorXd::Constant(1, 0.3), Boundary::Open));
  const sm::NonlinearRegulator reg = sm::nonlinear_regulator_mode<2, 1, 1>(drag, cruise, m, options());
  CHECK(reg.remainder.proven);
  CHECK(reg.mode.dynamics.A(0, 0) == doctest::Approx(-2.0 - 0.2 * 2.0));  // −2 − 0.2 v* at r0 = 2
  // Sampled: g(e, r) = −0.1 (r + e)² + 0.1 r² − 2 e − A e over the regions.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (std::size_t q = 0; q < reg.remainder.regions.size(); ++q) {
    const Interval& om = reg.remainder.regions[q](0);
    const Interval& w = reg.remainder.remainders[q](0);
    for (int s = 0; s < 2000; ++s) {
      const double e = om.lower() + U(rng) * (om.upper() - om.lower()), r = 1.0 + 2.0 * U(rng);
      const double g = -0.1 * (r + e) * (r + e) + 0.1 * r * r - 2.0 * e - reg.mode.dynamics.A(0, 0) * e;
      CHECK(g >= w.lower() - 1e-13);
      CHECK(g <= w.upper() + 1e-13);
    }
  }
  // A controller that also feeds back the free position: the tracked row depends on it.
  const auto feeds_p = [](const auto& x, const auto& r) {
    using S = std::decay_t<decltype(x[0])>;
    return std::array<S, 1>{S(0.1 * (r[0] * r[0])) - 2.0 * (x[1] - r[0]) - 0.5 * x[0]};
  };
  try {
    (void)sm::nonlinear_regulator_mode<2, 1, 1>(drag, feeds_p, m, options());
    FAIL("a controller feeding back a free coordinate was accepted");
  } catch (const sm::PlantError& e) {
    MESSAGE(std::string(e.what()));
    CHECK(e.field() == "plant");
    CHECK(std::string(e.what()).find("free coordinate") != std::string::npos);
  }
}

TEST_CASE("nonlinear_regulator_mode: an additive disturbance is kept and bounded with the remainder; simulated trajectories under it stay in the regions") {
  // θ'' = −a sin θ − c θ' + u + w, |w| ≤ 0.3: given as dynamics.B = [0; 1] over (θ, ω).
  sr::SetpointMode sets = pendulum_sets(0.2);
  sets.dynamics.B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  sets.dynamics.disturbance = {{INFINITY, Zonotope(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Constant(1, 1, 0.3))}};
  const sm::NonlinearRegulator reg = sm::nonlinear_regulator_mode<2, 1, 1>(pendulum, holder, sets, options());
  REQUIRE(reg.remainder.proven);
  REQUIRE(reg.mode.dynamics.B.cols() == 2);  // the given column first, then the remainder's
  CHECK(reg.mode.dynamics.B.col(0) == sets.dynamics.B.col(0));
  CHECK(reg.mode.dynamics.B.col(1) == Eigen::Vector2d(0, 1));
  const sm::NonlinearRegulator calm = sm::nonlinear_regulator_mode<2, 1, 1>(pendulum, holder, pendulum_sets(0.2), options());
  // The disturbance widens the regions (the remainder is taken over larger errors).
  CHECK(reg.remainder.regions.back()(0).upper() > calm.remainder.regions.back()(0).upper());
  // Simulation with w switching between ±0.3 every 0.37 s (and constant corners) stays inside.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const auto& ends = reg.remainder.piece_ends;
  for (int run = 0; run < 60; ++run) {
    const double r = -0.5 + U(rng), ang = 6.283185307179586 * U(rng);
    const double rad = 0.2 * (run % 3 == 0 ? 0.999999 : std::sqrt(U(rng)));
    std::array<double, 2> x{r + rad * std::cos(ang), rad * std::sin(ang)};
    const double h = 0.002;
    std::size_t q = 0;
    for (double t = 0; t < reg.remainder.verified_until; t += h) {
      while (t >= ends[q]) ++q;
      const IntervalVector& om = reg.remainder.regions[q];
      REQUIRE(x[0] - r > om(0).lower());
      REQUIRE(x[0] - r < om(0).upper());
      REQUIRE(x[1] > om(1).lower());
      REQUIRE(x[1] < om(1).upper());
      const double w = run % 4 == 0 ? 0.3 : run % 4 == 1 ? -0.3 : (static_cast<int>(t / 0.37) % 2 ? 0.3 : -0.3);
      auto field = [&](const std::array<double, 2>& p) {
        std::array<double, 2> d = rhs(p, r);
        d[1] += w;
        return d;
      };
      auto add = [](const std::array<double, 2>& p, const std::array<double, 2>& d, double s) {
        return std::array<double, 2>{p[0] + s * d[0], p[1] + s * d[1]};
      };
      const auto k1 = field(x), k2 = field(add(x, k1, h / 2)), k3 = field(add(x, k2, h / 2)), k4 = field(add(x, k3, h));
      for (std::size_t i = 0; i < 2; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  // A disturbance matrix that does not fit is refused, naming the mode.
  sr::SetpointMode bad = sets;
  const auto build_bad = [&] { (void)sm::nonlinear_regulator_mode<2, 1, 1>(pendulum, holder, bad, options()); };
  bad.dynamics.B = Eigen::MatrixXd::Zero(3, 1);
  CHECK_THROWS_WITH_AS(build_bad(), doctest::Contains("one row per tracked coordinate"), sm::PlantError);
  bad = sets;
  bad.dynamics.disturbance.clear();
  CHECK_THROWS_WITH_AS(build_bad(), doctest::Contains("expected disturbance pieces"), sm::PlantError);
  bad = sets;
  bad.dynamics.A = Eigen::MatrixXd::Identity(2, 2);
  CHECK_THROWS_WITH_AS(build_bad(), doctest::Contains("dynamics.A empty"), sm::PlantError);
}
