#pragma once
// Forward-mode automatic differentiation with a fixed number of directions, templated on the
// scalar type so that the same vector field gives
//   double                         -> values (simulation),
//   Dual<double, N>                -> the Jacobian at a point (the linearisation A),
//   Dual<Interval, N>              -> an enclosure of the Jacobian over a box (mean-value form),
//   Dual<Dual<Interval, N>, N>     -> an enclosure of the Hessians over a box (Lagrange form).
//
// The functions here (+, -, *, /, sin, cos) are what a plant may use, in namespace ad;
// a plant calls ad::sin / ad::cos so that intervals get the outward-widened versions below
// (Boost's rounded_transc_std relies on the C library's sin/cos, which is not correctly
// rounded: we widen each bound by a few ulps, see widen()).

#include <array>
#include <cfenv>
#include <cmath>
#include <limits>

#include <switchyard/sets/interval.hpp>

namespace switchyard::model::ad {

/// Widens an interval by `ulps` units in the last place on each side (never shrinks it).
inline Interval widen(const Interval& x, int ulps = 4) {
  double lo = x.lower();
  double hi = x.upper();
  for (int k = 0; k < ulps; ++k) {
    lo = std::nextafter(lo, -std::numeric_limits<double>::infinity());
    hi = std::nextafter(hi, std::numeric_limits<double>::infinity());
  }
  return Interval(lo, hi);
}

inline double sin(double x) { return std::sin(x); }
inline double cos(double x) { return std::cos(x); }
/// A point interval [c, c] takes the C library's value at c, widened by the same 4 ulps: Boost's
/// argument reduction subtracts a multiple of an interval 2π even for c = 0, so sin([0, 0])
/// would come out about ±1e-15 wide (an equilibrium residual that is exactly 0 would not be).
/// Only in the default rounding mode, in which the C library's sin and cos are within 1 ulp.
inline bool point_in_nearest_mode(const Interval& x) {
  return x.lower() == x.upper() && std::isfinite(x.lower()) && std::fegetround() == FE_TONEAREST;
}
inline Interval sin(const Interval& x) {
  const Interval s = point_in_nearest_mode(x) ? widen(Interval(std::sin(x.lower()))) : widen(boost::numeric::sin(x));
  return Interval(std::max(s.lower(), -1.0), std::min(s.upper(), 1.0));
}
inline Interval cos(const Interval& x) {
  const Interval c = point_in_nearest_mode(x) ? widen(Interval(std::cos(x.lower()))) : widen(boost::numeric::cos(x));
  return Interval(std::max(c.lower(), -1.0), std::min(c.upper(), 1.0));
}

/// v + Σ_i d[i] ε_i with ε_i ε_j = 0.
template <class S, int N>
struct Dual {
  S v;
  std::array<S, N> d;

  Dual() : v(0.0) { d.fill(S(0.0)); }
  Dual(double c) : v(c) { d.fill(S(0.0)); }  // NOLINT: implicit like a scalar literal
  Dual(const S& c, int)  // value with zero derivatives (the int tags this constructor)
      : v(c) {
    d.fill(S(0.0));
  }
  /// The independent variable number i (0 <= i < N) with value c.
  static Dual variable(const S& c, int i) {
    Dual r(c, 0);
    r.d[static_cast<std::size_t>(i)] = S(1.0);
    return r;
  }
};

template <class S, int N>
Dual<S, N> operator+(const Dual<S, N>& a, const Dual<S, N>& b) {
  Dual<S, N> r(a.v + b.v, 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <class S, int N>
Dual<S, N> operator-(const Dual<S, N>& a, const Dual<S, N>& b) {
  Dual<S, N> r(a.v - b.v, 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = a.d[i] - b.d[i];
  return r;
}
template <class S, int N>
Dual<S, N> operator-(const Dual<S, N>& a) {
  Dual<S, N> r(-a.v, 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = -a.d[i];
  return r;
}
template <class S, int N>
Dual<S, N> operator*(const Dual<S, N>& a, const Dual<S, N>& b) {
  Dual<S, N> r(a.v * b.v, 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
template <class S, int N>
Dual<S, N> operator/(const Dual<S, N>& a, const Dual<S, N>& b) {
  const S q = a.v / b.v;
  Dual<S, N> r(q, 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = (a.d[i] - q * b.d[i]) / b.v;
  return r;
}
template <class S, int N>
Dual<S, N> operator+(const Dual<S, N>& a, double c) {
  Dual<S, N> r = a;
  r.v = a.v + c;
  return r;
}
template <class S, int N>
Dual<S, N> operator+(double c, const Dual<S, N>& a) {
  return a + c;
}
template <class S, int N>
Dual<S, N> operator-(const Dual<S, N>& a, double c) {
  Dual<S, N> r = a;
  r.v = a.v - c;
  return r;
}
template <class S, int N>
Dual<S, N> operator-(double c, const Dual<S, N>& a) {
  Dual<S, N> r = -a;
  r.v = c - a.v;
  return r;
}
template <class S, int N>
Dual<S, N> operator*(const Dual<S, N>& a, double c) {
  Dual<S, N> r(a.v * c, 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = a.d[i] * c;
  return r;
}
template <class S, int N>
Dual<S, N> operator*(double c, const Dual<S, N>& a) {
  return a * c;
}
template <class S, int N>
Dual<S, N> operator/(const Dual<S, N>& a, double c) {
  Dual<S, N> r(a.v / c, 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = a.d[i] / c;
  return r;
}

template <class S, int N>
Dual<S, N> sin(const Dual<S, N>& a);
template <class S, int N>
Dual<S, N> cos(const Dual<S, N>& a);

template <class S, int N>
Dual<S, N> sin(const Dual<S, N>& a) {
  const S c = ad::cos(a.v);
  Dual<S, N> r(ad::sin(a.v), 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = c * a.d[i];
  return r;
}
template <class S, int N>
Dual<S, N> cos(const Dual<S, N>& a) {
  const S s = ad::sin(a.v);
  Dual<S, N> r(ad::cos(a.v), 0);
  for (std::size_t i = 0; i < N; ++i) r.d[i] = -(s * a.d[i]);
  return r;
}

}  // namespace switchyard::model::ad
