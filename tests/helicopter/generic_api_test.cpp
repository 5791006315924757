// The helicopter's modes are built by the generic API (model::nonlinear_regulator_mode, see
// modes.cpp): the remainder bound against sampling of the true remainder on the plant
// (2.3)-(2.4), hover's unbounded R_1 through translation invariance, and the Superposed
// verification against reach's tube (docs/modelling.md, docs/helicopter.md).

#include <doctest/doctest.h>

#include <switchyard/helicopter/modes.hpp>
#include <switchyard/model.hpp>
#include <switchyard/reach.hpp>

#include <algorithm>
#include <limits>
#include <random>
#include <utility>
#include <vector>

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

// The true remainder g(e, r) = F_T(x*(r) + e, r) − A e in double (Controller::closed_loop, not
// the AD path), at `per_piece` samples of every visited Ω_q × R_i (a quarter on Ω_q's faces;
// hover's r anywhere in [−1000, 1000]²). Returns the smallest and the largest over rows and
// pieces (bounds above 1e-9) of the largest sampled |g| / bound: how tight the bound is.
std::pair<double, double> check_sampled_remainder(const h::HelicopterMode& m, int per_piece, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const auto& T = m.mode.tracked;
  const Eigen::MatrixXd& A = m.mode.dynamics.A;
  const Box& R = m.mode.references;
  const auto k = static_cast<Eigen::Index>(T.size());
  double lo_tight = 1e300, hi_tight = 0;
  int outside = 0;
  for (std::size_t q = 0; q < m.regions.size(); ++q) {
    if (q > 0 && m.piece_ends[q - 1] >= m.verified_until) break;  // not visited by the tube
    const IntervalVector& om = m.regions[q];
    const IntervalVector& w = m.remainders[q];
    std::vector<double> worst(static_cast<std::size_t>(w.size()), 0.0);
    for (int s = 0; s < per_piece; ++s) {
      Eigen::VectorXd e(k);
      for (Eigen::Index a = 0; a < k; ++a) {
        const double t = s % 4 == 0 ? (U(rng) < 0.5 ? 0.0 : 1.0) : U(rng);
        e(a) = om(a).lower() + t * (om(a).upper() - om(a).lower());
      }
      std::array<double, 2> r{};
      for (int j = 0; j < 2; ++j) {
        const double lo = std::max(R.lower()(j), -1000.0), hi = std::min(R.upper()(j), 1000.0);
        r[static_cast<std::size_t>(j)] = lo + U(rng) * (hi - lo);
      }
      const auto xs = m.controller.equilibrium(r);
      h::State<double> x;
      for (int i = 0; i < h::kStateDim; ++i) x[static_cast<std::size_t>(i)] = xs(i);
      for (Eigen::Index a = 0; a < k; ++a) x[static_cast<std::size_t>(T[static_cast<std::size_t>(a)])] += e(a);
      const h::State<double> F = m.controller.closed_loop(x, r);
      Eigen::VectorXd xsT(k);
      for (Eigen::Index a = 0; a < k; ++a) xsT(a) = std::abs(xs(T[static_cast<std::size_t>(a)])) + 1.0;
      std::size_t c = 0;
      for (Eigen::Index a = 0; a < k; ++a) {
        const Eigen::Index xi = T[static_cast<std::size_t>(a)];
        const double Ae = A.row(a).dot(e);
        const double g = F[static_cast<std::size_t>(xi)] - Ae;
        // The double evaluation itself rounds: a few ulps of the terms, x = x* + e included
        // (e_T on T_M = 48 N loses the bits below 7e-15).
        const double slack = 64 * std::numeric_limits<double>::epsilon() *
                             (std::abs(F[static_cast<std::size_t>(xi)]) + A.row(a).cwiseAbs().dot(e.cwiseAbs() + xsT));
        const bool row = c < m.remainder_rows.size() && m.remainder_rows[c] == xi;
        const Interval b = row ? w(static_cast<Eigen::Index>(c++)) : Interval(0.0);
        if (g < b.lower() - slack || g > b.upper() + slack) {
          if (outside < 5) MESSAGE("piece " << q << ", row " << xi << ": g = " << g << " outside [" << b.lower() << ", " << b.upper() << "]");
          ++outside;
        }
        if (row) worst[c - 1] = std::max(worst[c - 1], std::abs(g));
      }
    }
    for (Eigen::Index c = 0; c < w.size(); ++c) {
      const double bound = std::max(std::abs(w(c).lower()), std::abs(w(c).upper()));
      if (bound < 1e-9) continue;
      lo_tight = std::min(lo_tight, worst[static_cast<std::size_t>(c)] / bound);
      hi_tight = std::max(hi_tight, worst[static_cast<std::size_t>(c)] / bound);
    }
  }
  CHECK(outside == 0);
  return {lo_tight, hi_tight};
}

}  // namespace

TEST_CASE("generic API: the helicopter's four modes, no sampled true remainder outside the bound, hover through translation invariance") {
  const std::vector<h::HelicopterMode> modes = h::build_modes();
  for (const h::HelicopterMode& m : modes) {
    CAPTURE(m.mode.name);
    REQUIRE(m.fixed_point);
    CHECK(m.translation_invariant);
    // The model API's A is the helicopter's own linearisation (forward-mode AD both), bit for bit.
    const auto A8 = h::linearisation(m.controller);
    for (std::size_t a = 0; a < m.mode.tracked.size(); ++a)
      for (std::size_t b = 0; b < m.mode.tracked.size(); ++b)
        CHECK(m.mode.dynamics.A(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) == A8(m.mode.tracked[a], m.mode.tracked[b]));
    CHECK(m.remainder_rows == std::vector<Eigen::Index>{h::VX, h::VZ, h::OMEGA});
    const auto [lo, hi] = check_sampled_remainder(m, 400, 11);
    MESSAGE(m.mode.name << ": largest |w| " << largest(m.remainders) << ", " << m.iterations
                        << " iterations; largest sampled |g| / bound per row and piece from " << lo << " to " << hi);
    CHECK(lo > 0.05);  // not vacuous: within a factor 20 of what is sampled on every row and piece
  }
  CHECK(std::isinf(modes[0].mode.references.upper()(0)));  // hover keeps R_1 = R²
}

// About 15 s (cruise and ascend built with both verifications): in the long suite.
TEST_SUITE("long") {
TEST_CASE("generic API: the Superposed verification is no looser than reach's tube on the helicopter") {
  for (h::ModeKind kind : {h::ModeKind::Cruise, h::ModeKind::Ascend}) {
    CAPTURE(h::mode_name(kind));
    const h::HelicopterMode own = h::build_mode(kind);  // Superposed
    REQUIRE(own.fixed_point);
    const h::Controller c = own.controller;
    reach::SetpointMode sets = h::paper_mode_without_remainder(kind, c);
    sets.dynamics = {};
    const auto f = [p = c.params](const auto& x, const auto& u) { return h::plant(x, u[0], u[1], p); };
    const auto k = [c](const auto& x, const auto& r) { return c.input(x, r); };
    sm::FixedPointOptions o = h::RemainderOptions{}.fixed_point();
    o.verification = sm::FixedPointOptions::Verification::Reach;
    const sm::NonlinearRegulator viareach = sm::nonlinear_regulator_mode<h::kStateDim, 2, 2>(f, k, sets, o, 1);
    REQUIRE(viareach.remainder.proven);
    const double a = largest(own.remainders), b = largest(viareach.remainder.remainders);
    MESSAGE(h::mode_name(kind) << ": largest |w| Superposed " << a << " (" << own.iterations << " iterations), Reach " << b << " ("
                               << viareach.remainder.iterations << ")");
    CHECK(a < b);
    // Per row and piece: Superposed is the tighter on the early pieces, where the remainder is
    // large and the stiff loop's per-step allowance in reach's tube costs most; late pieces
    // (remainders below 1e-3) can go either way.
    int tighter = 0, looser = 0;
    for (std::size_t q = 0; q < own.remainders.size(); ++q)
      for (Eigen::Index r = 0; r < own.remainders[q].size(); ++r) {
        const Interval& x = own.remainders[q](r);
        const Interval& y = viareach.remainder.remainders[q](r);
        const double mx = std::max(-x.lower(), x.upper()), my = std::max(-y.lower(), y.upper());
        (mx <= my ? tighter : looser) += 1;
        if (my > 1e-3) CHECK(mx <= my);
      }
    MESSAGE("rows x pieces with a smaller bound: Superposed " << tighter << ", Reach " << looser);
  }
}
}  // TEST_SUITE("long")
