#pragma once
// A nonlinear plant under a tracking controller, turned into a mode with a sound remainder.
//
// The user writes the plant ẋ = f(x, u) and the controller u = k(x, r) once, as generic
// callables templated on the scalar type S (double, ad::Dual<...>, Interval; use ad::sin and
// ad::cos):
//     auto f = [](const auto& x, const auto& u) { ... return std::array<S, N>{...}; };
//     auto k = [](const auto& x, const auto& r) { ... return std::array<S, U>{...}; };
// with x a std::array<S, N>, u a std::array<S, U> and r a std::array<S, M>. With
// F(x, r) = f(x, k(x, r)) and the mode's equilibrium map x*(r) (which must be an equilibrium:
// F_T(x*(r), r) = 0 on the tracked rows, up to what the remainder absorbs), the error
// e = x_T − x*_T(r) obeys ė = A e + g(e, r) with
//     A = ∂F_T/∂x_T at (x*(r0), r0),  r0 the centre of R_i (forward-mode AD, exact to rounding),
//     g(e, r) = F_T(x*(r) + e, r) − A e.
// g is enclosed over a box Ω of errors and over all of R_i by two interval forms, intersected:
//     mean value:  g ∈ F_T(x*(r0), r0) + ([∂_e F_T](box) − A) e + [∂_r F_T](box) (r − r0),
//     Lagrange:    g ∈ g(0, R) + ([∂_e F_T](0 × R) − A) e + ½ eᵀ [∂²_e F_T](box) e,
//                  g(0, R) by the mean-value form in r alone,
// box = hull(Ω ∪ {0}) × R_i, derivatives by nested forward-mode AD over outward-rounded
// intervals. Free coordinates (not tracked) enter as the whole real line: when the tracked rows
// depend on them the bound is infinite and the fixed point fails, naming them. The remainder
// fixed point (remainder_fixed_point.hpp) then finds regions the tube never leaves.
//
// Translation invariance: when ∂_r F_T(x*(r) + e, r), enclosed over every state and all of R_i,
// is exactly 0 (reference_sensitivity), g(e, r) = g(e, r0) for every r ∈ R_i, and both forms are
// taken at r0 alone. This is what lets R_i be unbounded (hover-like modes, R_i = R^m): the
// closed loop in error coordinates is the same at every reference. Otherwise R_i must be bounded.

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/model/dual.hpp>
#include <switchyard/model/plant_error.hpp>
#include <switchyard/model/remainder_fixed_point.hpp>
#include <switchyard/reach/hurwitz.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets/interval.hpp>

namespace switchyard::model {

struct NonlinearRegulator {
  reach::SetpointMode mode;           ///< with the remainder pieces (proven, or the call throws)
  Eigen::MatrixXd jacobian;           ///< ∂F/∂x at (x*(r0), r0), n × n
  reach::HurwitzProof hurwitz;        ///< of the tracked block A
  RemainderBound remainder;           ///< the fixed point's evidence (regions, bounds, report)
  /// ∂_r F_T was proven exactly 0 over all states and R_i: g was enclosed at r0 alone.
  bool translation_invariant = false;
  std::string report;
};

namespace detail {

/// The non-template part: proves A Hurwitz, picks the remainder rows from the first region,
/// runs the fixed point, writes the report. `g_all(Ω)` encloses g over all k tracked rows.
NonlinearRegulator finish_nonlinear(const reach::SetpointMode& sets, const Eigen::MatrixXd& jacobian,
                                    const std::function<IntervalVector(const IntervalVector&)>& g_all,
                                    const FixedPointOptions& options, bool translation_invariant);
/// Checks the sets' dimensions, the tracked coordinates and that dynamics holds at most an
/// additive disturbance (PlantError "mode" / "tracked").
void check_nonlinear_sets(const reach::SetpointMode& sets, Eigen::Index n, Eigen::Index m);
/// Whether `sensitivity` (reference_sensitivity) is exactly 0: translation invariance proven.
/// Throws PlantError "mode" when R_i is unbounded and it is not, naming a row and its enclosure.
bool check_references(const reach::SetpointMode& sets, const IntervalMatrix& sensitivity);
/// r0_j: the centre of R_i, on an unbounded coordinate 0 clamped into R_i (reach's origin).
double reference_origin(const reach::SetpointMode& sets, Eigen::Index j);

/// F(x*(r) + e, r) for one scalar type: e (n) and r (m) as S; free coordinates' errors as given.
template <int N, int U, int M, class S, class Plant, class Control>
std::array<S, N> closed_loop(const Plant& f, const Control& k, const reach::SetpointMode& sets, const std::array<S, N>& e,
                             const std::array<S, M>& r) {
  std::array<S, N> x;
  for (int i = 0; i < N; ++i) {
    S v = e[static_cast<std::size_t>(i)] + sets.equilibrium_offset(i);
    for (int j = 0; j < M; ++j)
      if (sets.equilibrium_map(i, j) != 0.0) v = v + sets.equilibrium_map(i, j) * r[static_cast<std::size_t>(j)];
    x[static_cast<std::size_t>(i)] = v;
  }
  const std::array<S, U> u = k(x, r);
  return f(x, u);
}

inline Interval whole() { return Interval::whole(); }

/// The two interval forms of g over Ω × one sub-box [rlo, rhi] of R_i (expanded about the
/// sub-box centre), intersected (header comment). `is_tracked[i]`: coordinate i is tracked.
template <int N, int U, int M, class Plant, class Control>
IntervalVector remainder_on_subbox(const Plant& f, const Control& k, const reach::SetpointMode& sets, const Eigen::MatrixXd& A,
                                   const std::vector<bool>& is_tracked, const IntervalVector& omega,
                                   const std::array<double, M>& rlo, const std::array<double, M>& rhi) {
  constexpr int D = N + M;  // AD directions: every state error, then every reference
  using I = Interval;
  using DI = ad::Dual<I, D>;
  using DDI = ad::Dual<DI, D>;
  const auto& T = sets.tracked;
  const auto nk = static_cast<Eigen::Index>(T.size());
  std::array<I, N> ebox, e0;  // hull(Ω ∪ 0), and 0; free coordinates: the whole line
  for (int i = 0; i < N; ++i) ebox[static_cast<std::size_t>(i)] = e0[static_cast<std::size_t>(i)] = detail::whole();
  std::array<I, N> eom;  // Ω itself
  for (Eigen::Index a = 0; a < nk; ++a) {
    const auto c = static_cast<std::size_t>(T[static_cast<std::size_t>(a)]);
    ebox[c] = hull(omega(a), I(0.0));
    e0[c] = I(0.0);
    eom[c] = omega(a);
  }
  std::array<I, M> rbox, rpt;
  for (int j = 0; j < M; ++j) {
    const auto sj = static_cast<std::size_t>(j);
    rbox[sj] = I(rlo[sj], rhi[sj]);
    rpt[sj] = I(0.5 * (rlo[sj] + rhi[sj]));  // any point of the sub-box will do
  }
  // First derivatives over a box (value part: the box's range).
  auto first = [&](const std::array<I, N>& eb, const std::array<I, M>& rb) {
    std::array<DI, N> e;
    std::array<DI, M> r;
    for (int i = 0; i < N; ++i)
      e[static_cast<std::size_t>(i)] = is_tracked[static_cast<std::size_t>(i)] ? DI::variable(eb[static_cast<std::size_t>(i)], i)
                                                                                : DI(eb[static_cast<std::size_t>(i)], 0);
    for (int j = 0; j < M; ++j) r[static_cast<std::size_t>(j)] = DI::variable(rb[static_cast<std::size_t>(j)], N + j);
    return detail::closed_loop<N, U, M>(f, k, sets, e, r);
  };
  // Second derivatives over the box.
  std::array<DDI, N> e2;
  std::array<DDI, M> r2;
  for (int i = 0; i < N; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (is_tracked[si]) {
      DDI v(DI::variable(ebox[si], i), 0);
      v.d[si] = DI(I(1.0), 0);
      e2[si] = v;
    } else {
      e2[si] = DDI(DI(ebox[si], 0), 0);
    }
  }
  for (int j = 0; j < M; ++j) {
    const auto sj = static_cast<std::size_t>(N + j);
    DDI v(DI::variable(rbox[static_cast<std::size_t>(j)], N + j), 0);
    v.d[sj] = DI(I(1.0), 0);
    r2[static_cast<std::size_t>(j)] = v;
  }
  const std::array<DI, N> Fbox = first(ebox, rbox);   // J over hull(Ω ∪ 0) × R
  const std::array<DI, N> Fzero = first(e0, rbox);    // J over {0} × R, and ∂_r F there
  std::array<I, M> rr0;
  for (int j = 0; j < M; ++j) rr0[static_cast<std::size_t>(j)] = rpt[static_cast<std::size_t>(j)];
  std::array<I, N> z = e0;
  const std::array<I, N> Fpoint = detail::closed_loop<N, U, M>(f, k, sets, z, rr0);  // F(x*(r0), r0)
  const std::array<DDI, N> F2 = detail::closed_loop<N, U, M>(f, k, sets, e2, r2);
  IntervalVector out(nk);
  for (Eigen::Index a = 0; a < nk; ++a) {
    const auto i = static_cast<std::size_t>(T[static_cast<std::size_t>(a)]);
    // mean value in (e, r)
    I mv = Fpoint[i];
    for (Eigen::Index b = 0; b < nk; ++b) {
      const auto j = static_cast<std::size_t>(T[static_cast<std::size_t>(b)]);
      mv += (Fbox[i].d[j] - I(A(a, b))) * eom[j];
    }
    I g0 = Fpoint[i];  // g(0, R) by the mean value in r
    for (int j = 0; j < M; ++j) {
      const I dr = rbox[static_cast<std::size_t>(j)] - rpt[static_cast<std::size_t>(j)];
      mv += Fbox[i].d[static_cast<std::size_t>(N + j)] * dr;
      g0 += Fzero[i].d[static_cast<std::size_t>(N + j)] * dr;
    }
    // Lagrange in e
    I lag = g0;
    for (Eigen::Index b = 0; b < nk; ++b) {
      const auto j = static_cast<std::size_t>(T[static_cast<std::size_t>(b)]);
      lag += (Fzero[i].d[j] - I(A(a, b))) * eom[j];
      lag += I(0.5) * F2[i].d[j].d[j] * boost::numeric::square(eom[j]);
      for (Eigen::Index c = b + 1; c < nk; ++c) {
        const auto l = static_cast<std::size_t>(T[static_cast<std::size_t>(c)]);
        lag += F2[i].d[j].d[l] * (eom[j] * eom[l]);
      }
    }
    out(a) = boost::numeric::overlap(lag, mv) ? boost::numeric::intersect(lag, mv) : hull(lag, mv);
  }
  return out;
}

/// ∂_r F_T(x*(r) + e, r) over every state error (tracked and free: the whole line) and every
/// r ∈ R_i, one row per tracked coordinate (Dual<Interval, M>). Exactly 0 everywhere proves the
/// closed loop translation-invariant in r: ∂_r F_T encloses the derivative at every real point,
/// so F_T(x*(r) + e, r) = F_T(x*(r0) + e, r0) on the convex R_i (Boost.Interval's 0 · (−∞, ∞) = 0
/// is the real product 0 · x = 0 for every real x). A division by a quantity that can be 0
/// makes the enclosure infinite or NaN, never exactly 0.
template <int N, int U, int M, class Plant, class Control>
IntervalMatrix reference_sensitivity(const Plant& f, const Control& k, const reach::SetpointMode& sets) {
  using DI = ad::Dual<Interval, M>;
  std::array<DI, N> e;
  for (int i = 0; i < N; ++i) e[static_cast<std::size_t>(i)] = DI(Interval::whole(), 0);
  std::array<DI, M> r;
  for (int j = 0; j < M; ++j)
    r[static_cast<std::size_t>(j)] = DI::variable(Interval(sets.references.lower()(j), sets.references.upper()(j)), j);
  const std::array<DI, N> F = closed_loop<N, U, M>(f, k, sets, e, r);
  const auto nk = static_cast<Eigen::Index>(sets.tracked.size());
  IntervalMatrix S(nk, M);
  for (Eigen::Index a = 0; a < nk; ++a)
    for (int j = 0; j < M; ++j)
      S(a, j) = F[static_cast<std::size_t>(sets.tracked[static_cast<std::size_t>(a)])].d[static_cast<std::size_t>(j)];
  return S;
}

}  // namespace detail

/// The mode of the nonlinear closed loop. `sets` gives everything but the dynamics' A (as for
/// regulator_mode). An additive disturbance on the tracked rows,
/// ẋ_T = f_T(x, u) + B w with w(t) in the pieces W(t), is given as sets.dynamics.B (one row per
/// tracked coordinate) and sets.dynamics.disturbance; it is kept, and the remainder columns are
/// appended after it. When ∂_r F_T is proven exactly 0 over all states and R_i
/// (reference_sensitivity: the closed loop is translation-invariant in r, e.g. the plant does not
/// depend on the coordinates the equilibrium moves and the controller acts on x − x*(r)), g does
/// not depend on r: it is enclosed at r0 alone, and R_i may be unbounded (a hover mode with
/// R_i = R²). Otherwise R_i must be bounded and the remainder is enclosed on each of
/// reference_splits^M sub-boxes of R_i and the hulls joined (cost: that many evaluations per
/// region). r0 is the centre of R_i (on unbounded coordinates 0, clamped into R_i, as reach's
/// reference origin). Throws PlantError: "mode" for sets that do not fit
/// (dimensions N, M; an unbounded R_i without proven invariance; dynamics.A given, or B without pieces), "K" when A is not proven Hurwitz (the
/// controller does not stabilise the linearisation), "plant" when no remainder fixed point is
/// found (the report names the coordinate and piece that grew) or a tracked row depends on a
/// free coordinate.
template <int N, int U, int M, class Plant, class Control>
NonlinearRegulator nonlinear_regulator_mode(const Plant& f, const Control& k, const reach::SetpointMode& sets,
                                            const FixedPointOptions& options = {}, int reference_splits = 16) {
  detail::check_nonlinear_sets(sets, N, M);
  if (reference_splits < 1 || std::pow(static_cast<double>(reference_splits), M) > 65536.0)
    throw PlantError("mode", "expected reference_splits >= 1 with reference_splits^M <= 65536 sub-boxes");
  const bool invariant = detail::check_references(sets, detail::reference_sensitivity<N, U, M>(f, k, sets));
  using D1 = ad::Dual<double, N>;
  std::array<double, M> r0;
  for (int j = 0; j < M; ++j) r0[static_cast<std::size_t>(j)] = detail::reference_origin(sets, j);
  // A: the Jacobian at the equilibrium of r0.
  std::array<D1, N> e1;
  for (int i = 0; i < N; ++i) e1[static_cast<std::size_t>(i)] = D1::variable(0.0, i);
  std::array<D1, M> r1;
  for (int j = 0; j < M; ++j) r1[static_cast<std::size_t>(j)] = D1(r0[static_cast<std::size_t>(j)]);
  const std::array<D1, N> F1 = detail::closed_loop<N, U, M>(f, k, sets, e1, r1);
  Eigen::MatrixXd J(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) J(i, j) = F1[static_cast<std::size_t>(i)].d[static_cast<std::size_t>(j)];

  const auto& T = sets.tracked;
  const auto kk = static_cast<Eigen::Index>(T.size());
  std::vector<bool> is_tracked(N, false);
  for (auto c : T) is_tracked[static_cast<std::size_t>(c)] = true;
  Eigen::MatrixXd A(kk, kk);
  for (Eigen::Index a = 0; a < kk; ++a)
    for (Eigen::Index b = 0; b < kk; ++b) A(a, b) = J(T[static_cast<std::size_t>(a)], T[static_cast<std::size_t>(b)]);

  // Interval evaluation over a whole R_i suffers from dependency (x*(r) and r enter F twice and
  // do not cancel): an equilibrium residual that is exactly 0 comes out as ±|∂_r F| |R_i|. Over
  // `reference_splits` sub-boxes per reference coordinate the excess shrinks quadratically.
  // A translation-invariant closed loop needs r0 alone.
  const int splits = invariant ? 1 : reference_splits;
  const auto g_all = [f, k, &sets, A, is_tracked, splits, invariant, r0](const IntervalVector& omega) {
    IntervalVector out;
    std::array<int, M> idx{};
    for (;;) {
      std::array<double, M> lo, hi;
      for (int j = 0; j < M; ++j) {
        const auto sj = static_cast<std::size_t>(j);
        const double a = sets.references.lower()(j), b = sets.references.upper()(j);
        const double h = (b - a) / splits;
        lo[sj] = invariant ? r0[sj] : idx[sj] == 0 ? a : a + h * idx[sj];
        hi[sj] = invariant ? r0[sj] : idx[sj] + 1 == splits ? b : a + h * (idx[sj] + 1);
        // Neighbouring sub-boxes share their end points, so the union is all of R_i.
      }
      const IntervalVector g = detail::remainder_on_subbox<N, U, M>(f, k, sets, A, is_tracked, omega, lo, hi);
      if (out.size() == 0) {
        out = g;
      } else {
        for (Eigen::Index a = 0; a < g.size(); ++a) out(a) = hull(out(a), g(a));
      }
      int j = 0;
      while (j < M && ++idx[static_cast<std::size_t>(j)] == splits) idx[static_cast<std::size_t>(j++)] = 0;
      if (j == M) break;
    }
    return out;
  };
  return detail::finish_nonlinear(sets, J, g_all, options, invariant);
}

}  // namespace switchyard::model
