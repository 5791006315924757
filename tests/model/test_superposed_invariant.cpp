// The remainder fixed point's Superposed verification (added_disturbance.hpp) and translation
// invariance in the reference (an unbounded R_i), on a position hold with quadratic drag:
// p' = v, v' = u − c v |v|... written polynomially as v' = u − c v², held at p = r by
// u = −K0 (p − r) − K1 v. Its closed loop in error coordinates does not depend on r.

#include <doctest/doctest.h>

#include <switchyard/model.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

namespace {

using namespace switchyard;
namespace sm = switchyard::model;
namespace sr = switchyard::reach;

constexpr double kDrag = 0.3, kK0 = 1.0, kK1 = 2.0;
const auto drag_plant = [](const auto& x, const auto& u) {
  using S = std::decay_t<decltype(x[0])>;
  return std::array<S, 2>{x[1], u[0] - kDrag * (x[1] * x[1])};
};
const auto hold = [](const auto& x, const auto& r) {
  using S = std::decay_t<decltype(x[0])>;
  return std::array<S, 1>{S(0.0) - kK0 * (x[0] - r[0]) - kK1 * x[1]};
};
// Not invariant: a feed-forward that depends on the reference itself.
const auto hold_biased = [](const auto& x, const auto& r) {
  using S = std::decay_t<decltype(x[0])>;
  return std::array<S, 1>{S(0.1 * r[0]) - kK0 * (x[0] - r[0]) - kK1 * x[1]};
};

sr::SetpointMode hold_sets(const Box& R) {
  sr::SetpointMode m{.name = "hold",
                     .state_names = {"p", "v"},
                     .references = R,
                     .equilibrium_offset = Eigen::VectorXd::Zero(2),
                     .equilibrium_map = (Eigen::MatrixXd(2, 1) << 1, 0).finished(),
                     .tracked = {0, 1},
                     .dynamics = {},
                     .initial_base = ProductSet(2),
                     .initial_shift = (Eigen::MatrixXd(2, 1) << 1, 0).finished(),
                     .constraints = ProductSet(2)};
  m.initial_base.add({0, 1}, Ball(Eigen::Vector2d::Zero(), 0.5, Boundary::Open));
  return m;
}

sm::FixedPointOptions options(sm::FixedPointOptions::Verification v) {
  sm::FixedPointOptions o;
  o.piece_ends = {0.25, 0.5, 1.0, 2.0, 4.0, 8.0};
  o.tube.step = 0.01;
  o.tube.horizon = 20.0;
  o.verification = v;
  return o;
}

double largest(const std::vector<IntervalVector>& ws) {
  double m = 0;
  for (const auto& w : ws)
    for (Eigen::Index i = 0; i < w.size(); ++i) m = std::max({m, std::abs(w(i).lower()), std::abs(w(i).upper())});
  return m;
}

std::array<double, 2> rhs(const std::array<double, 2>& x, double r) { return drag_plant(x, hold(x, std::array<double, 1>{r})); }

// RK4 runs of the true closed loop from S(r) (a third on its boundary), r anywhere in
// [−1e4, 1e4]: the errors stay strictly inside the regions for the whole verified time.
void check_simulated(const sm::RemainderBound& rb, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  int inside_runs = 0;
  for (int run = 0; run < 100; ++run) {
    const double r = -1e4 + 2e4 * U(rng);
    const double a = N(rng), b = N(rng), nrm = std::hypot(a, b);
    const double rad = 0.5 * (run % 3 == 0 ? 0.999999 : std::sqrt(U(rng)));
    std::array<double, 2> x{r + rad * a / nrm, rad * b / nrm};
    const double h = 0.002;
    std::size_t q = 0;
    bool ok = true;
    for (double t = 0; t < rb.verified_until && ok; t += h) {
      while (t >= rb.piece_ends[q]) ++q;
      const IntervalVector& om = rb.regions[q];
      const double e0 = x[0] - r, e1 = x[1];
      ok = e0 > om(0).lower() && e0 < om(0).upper() && e1 > om(1).lower() && e1 < om(1).upper();
      auto add = [](const std::array<double, 2>& p, const std::array<double, 2>& d, double s) {
        return std::array<double, 2>{p[0] + s * d[0], p[1] + s * d[1]};
      };
      const auto k1 = rhs(x, r), k2 = rhs(add(x, k1, h / 2), r), k3 = rhs(add(x, k2, h / 2), r), k4 = rhs(add(x, k3, h), r);
      for (std::size_t i = 0; i < 2; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    inside_runs += ok ? 1 : 0;
  }
  CHECK(inside_runs == 100);
}

}  // namespace

TEST_CASE("nonlinear_regulator_mode: a closed loop translation-invariant in r proves with R_i = R; sampled remainders and runs at any r stay in the bound") {
  using V = sm::FixedPointOptions::Verification;
  for (V v : {V::Reach, V::Superposed}) {
    CAPTURE(static_cast<int>(v));
    const sm::NonlinearRegulator reg = sm::nonlinear_regulator_mode<2, 1, 1>(drag_plant, hold, hold_sets(Box::unbounded(1)), options(v));
    CHECK(reg.translation_invariant);
    REQUIRE(reg.remainder.proven);
    CHECK(std::isinf(reg.mode.references.upper()(0)));
    CHECK(reg.report.find("translation-invariant") != std::string::npos);
    CHECK(reg.remainder.rows == std::vector<Eigen::Index>{1});
    // g(e, r) = −c (e_v)² on the v row, whatever r.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const Eigen::Matrix2d A = reg.mode.dynamics.A;
    double lo_tight = 1.0;
    for (std::size_t q = 0; q < reg.remainder.regions.size(); ++q) {
      const IntervalVector& om = reg.remainder.regions[q];
      const Interval& w = reg.remainder.remainders[q](0);
      double worst = 0;
      for (int s = 0; s < 4000; ++s) {
        auto pick = [&](const Interval& x) { return x.lower() + (s % 4 == 0 ? (U(rng) < 0.5 ? 0.0 : 1.0) : U(rng)) * (x.upper() - x.lower()); };
        const double e0 = pick(om(0)), e1 = pick(om(1)), r = -1e6 + 2e6 * U(rng);
        const std::array<double, 2> F = rhs({r + e0, e1}, r);
        const double g = F[1] - (A(1, 0) * e0 + A(1, 1) * e1);
        const double slack = 1e-15 * (1.0 + std::abs(r));  // r + e0 − r loses the low bits of e0
        CHECK(g >= w.lower() - slack);
        CHECK(g <= w.upper() + slack);
        worst = std::max(worst, std::abs(g));
      }
      lo_tight = std::min(lo_tight, worst / std::max(std::abs(w.lower()), std::abs(w.upper())));
    }
    MESSAGE("verification " << static_cast<int>(v) << ": " << reg.remainder.iterations << " iterations, largest |g| bound "
                            << largest(reg.remainder.remainders) << ", smallest tightness over pieces " << lo_tight);
    CHECK(lo_tight > 0.2);
    check_simulated(reg.remainder, 3);
  }
}

// Superposed treats each remainder interval as symmetric about 0; g = −c e_v² is one-sided, and
// this loop is not stiff (|A| δ = 0.02), so reach's tube is as good here. (On the helicopter's
// stiff inner loop Superposed is the tighter one: tests/helicopter/generic_api_test.cpp.)
TEST_CASE("nonlinear_regulator_mode: on a slow loop the Superposed verification is within 1% of reach's tube") {
  using V = sm::FixedPointOptions::Verification;
  const Box R(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  const sm::NonlinearRegulator a = sm::nonlinear_regulator_mode<2, 1, 1>(drag_plant, hold, hold_sets(R), options(V::Reach));
  const sm::NonlinearRegulator b = sm::nonlinear_regulator_mode<2, 1, 1>(drag_plant, hold, hold_sets(R), options(V::Superposed));
  REQUIRE(a.remainder.proven);
  REQUIRE(b.remainder.proven);
  MESSAGE("largest bound: Reach " << largest(a.remainder.remainders) << ", Superposed " << largest(b.remainder.remainders));
  CHECK(largest(b.remainder.remainders) <= largest(a.remainder.remainders) * 1.01);
}

TEST_CASE("nonlinear_regulator_mode: an unbounded R_i without translation invariance is refused, naming the row") {
  std::string what;
  try {
    (void)sm::nonlinear_regulator_mode<2, 1, 1>(drag_plant, hold_biased, hold_sets(Box::unbounded(1)),
                                                options(sm::FixedPointOptions::Verification::Reach));
  } catch (const sm::PlantError& e) {
    what = e.field() + ": " + e.message();
  }
  MESSAGE(what);
  CHECK(what.rfind("mode: ", 0) == 0);
  CHECK(what.find("translation-invariant") != std::string::npos);
  CHECK(what.find("the row of v") != std::string::npos);
  // Bounded, the same loop proves without the invariance.
  const Box R(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  const sm::NonlinearRegulator reg = sm::nonlinear_regulator_mode<2, 1, 1>(drag_plant, hold_biased, hold_sets(R),
                                                                          options(sm::FixedPointOptions::Verification::Reach));
  CHECK_FALSE(reg.translation_invariant);
}

TEST_CASE("step_factors: against the closed form of a non-normal A, and more sub-steps are never coarser") {
  // A = [[−a, c], [0, −a]]: e^{Aτ} = e^{−aτ} [[1, c τ], [0, 1]].
  const double a = 50.0, c = 400.0, delta = 0.02;
  const Eigen::Matrix2d A = (Eigen::Matrix2d() << -a, c, 0.0, -a).finished();
  const Eigen::MatrixXd G = Eigen::MatrixXd::Identity(2, 2);
  const sm::StepFactors f1 = sm::step_factors(A, G, delta, 1), f16 = sm::step_factors(A, G, delta, 16);
  // (up to the enclosures' rounding radii, on entries that are 0 in exact arithmetic)
  CHECK((f16.D.array() <= f1.D.array() + 1e-12).all());
  CHECK((f16.Gint.array() <= f1.Gint.array() + 1e-12).all());
  // Oracle: sup_τ |e^{Aτ} − I| and ∫_0^δ |e^{As}| ds on a fine grid (both entrywise).
  Eigen::Matrix2d sup = Eigen::Matrix2d::Zero(), integral = Eigen::Matrix2d::Zero();
  const int n = 20000;
  for (int j = 0; j <= n; ++j) {
    const double t = delta * j / n, e = std::exp(-a * t);
    const Eigen::Matrix2d P = (Eigen::Matrix2d() << e, c * t * e, 0.0, e).finished();
    sup = sup.cwiseMax((P - Eigen::Matrix2d::Identity()).cwiseAbs());
    if (j < n) integral += P.cwiseAbs() * (delta / n);  // left sums over decreasing |e^{As}|: above the integral
  }
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      CHECK(f16.D(i, j) >= sup(i, j));
      CHECK(f16.Gint(i, j) >= integral(i, j) * (1 - 1e-3));
    }
  MESSAGE("D (16 sub-steps) " << f16.D.maxCoeff() << ", (1 sub-step) " << f1.D.maxCoeff() << ", true sup " << sup.maxCoeff());
  CHECK(f1.D.maxCoeff() > 2 * f16.D.maxCoeff());  // |A| δ = 9: the single-step bound is far off
}
