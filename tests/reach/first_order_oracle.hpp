#pragma once
// Closed-form truth for first-order modes: x* = r, ė = −diag(k) e (k integer, no disturbance),
// S_i a box (fixed, or moving: S_i(r) = r + box), X_i a box, open or closed. Independent of
// reach: it shares no code with the tubes.
//
// The reading decided (docs/reach.md, "Verdicts"; the paper's Definition 2 and (3.3)):
// (r_i, r_j) ∈ R^ij iff every x0 ∈ S_i(r_i) lies in X_i and its own trajectory reaches
// S_j(r_j) at some time t ≥ 0 with x(s) ∈ X_i for all s ∈ [0, t] (each trajectory at its own
// time, first entry; not all at one common time).
//
// Per axis l the trajectory x_l(t) = r_l + (a − r_l) e^{−k_l t} moves monotonically from a to
// r_l, so x([0, t]) ⊆ X_i iff a ∈ X_i and x(t) ∈ X_i (intervals are convex), and the times at
// which x_l(t) ∈ J_l = S_jl ∩ X_il form an interval A_l(a) of [0, ∞). A state is good iff the
// intervals A_l(x0_l) meet; by Helly's theorem in one dimension iff they meet pairwise. So
// every state of the box S_i is good iff, per axis, every A_l(a) is non-empty, and for l ≠ m
// the latest left end over a ∈ S_il comes before the earliest right end over b ∈ S_im (with
// the open and closed ends and whether the sup and inf are attained). Left ends are
// monotone in a on each side of r_l, so their sup is at an end of S_il (or its limit), their
// inf likewise. Times t = ln(u)/k with u ≥ 1 rational compare exactly: ln(u1)/k1 ≤ ln(u2)/k2
// iff u1^k2 ≤ u2^k1. Everything is exact in rational arithmetic (Q = cpp_rational); the same
// template runs in double (logarithms) for the volume grids.

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <boost/multiprecision/cpp_int.hpp>

namespace first_order {

using Q = boost::multiprecision::cpp_rational;

/// An interval of the line with open or closed ends (empty when lo > hi, or lo == hi with an
/// open end).
template <class T>
struct Ival {
  T lo, hi;
  bool lo_closed = true, hi_closed = true;
  bool empty() const { return lo > hi || (lo == hi && !(lo_closed && hi_closed)); }
  bool contains(const T& v) const {
    return (v > lo || (v == lo && lo_closed)) && (v < hi || (v == hi && hi_closed));
  }
  bool inside(const Ival& o) const {  // this ⊆ o (this non-empty)
    const bool l = lo > o.lo || (lo == o.lo && (o.lo_closed || !lo_closed));
    const bool h = hi < o.hi || (hi == o.hi && (o.hi_closed || !hi_closed));
    return l && h;
  }
  Ival meet(const Ival& o) const {
    Ival r = *this;
    if (o.lo > lo || (o.lo == lo && !o.lo_closed)) {
      r.lo = o.lo;
      r.lo_closed = o.lo_closed && (o.lo != lo || lo_closed);
    }
    if (o.hi < hi || (o.hi == hi && !o.hi_closed)) {
      r.hi = o.hi;
      r.hi_closed = o.hi_closed && (o.hi != hi || hi_closed);
    }
    return r;
  }
  Ival mirrored() const { return {-hi, -lo, hi_closed, lo_closed}; }
  Ival shifted(const T& d) const { return {lo + d, hi + d, lo_closed, hi_closed}; }
};

/// How times t = ln(u)/k compare: exactly for Q, by logarithms for double.
inline int compare_times(const Q& u1, int k1, const Q& u2, int k2) {
  auto power = [](const Q& u, int k) {
    Q p = 1;
    for (int q = 0; q < k; ++q) p *= u;
    return p;
  };
  const Q a = power(u1, k2), b = power(u2, k1);
  return a < b ? -1 : (a > b ? 1 : 0);
}
inline int compare_times(double u1, int k1, double u2, int k2) {
  const double a = std::log(u1) / k1, b = std::log(u2) / k2;
  return a < b ? -1 : (a > b ? 1 : 0);
}

/// A time ln(u)/k (u ≥ 1), or +inf.
template <class T>
struct Time {
  bool inf = false;
  T u = 1;
  int k = 1;
};
template <class T>
int compare(const Time<T>& a, const Time<T>& b) {
  if (a.inf || b.inf) return a.inf == b.inf ? 0 : (a.inf ? 1 : -1);
  return compare_times(a.u, a.k, b.u, b.k);
}

/// An end of A(a) as an order key: (time, flag). Left ends: flag 0 closed, 1 open (an open
/// left end at t is later than a closed one). Right ends: flag 1 closed, 0 open. Then the left
/// end L and the right end R of two intervals leave a common point iff key(L) < key(R).
template <class T>
struct Key {
  Time<T> t;
  int flag = 0;
};
template <class T>
int compare(const Key<T>& a, const Key<T>& b) {
  const int c = compare(a.t, b.t);
  return c != 0 ? c : (a.flag < b.flag ? -1 : (a.flag > b.flag ? 1 : 0));
}

/// A sup (of left ends) or inf (of right ends) over a set of states, and whether attained.
/// A sup approached from below and not attained has flag 0, an inf approached from above flag 1.
template <class T>
struct Extreme {
  bool any = false;
  Key<T> key;
  bool attained = false;
};
template <class T>
void take(Extreme<T>& e, const Key<T>& k, bool attained, bool is_sup) {
  if (!e.any) {
    e = {true, k, attained};
    return;
  }
  const int c = compare(k, e.key);
  if (c == 0) e.attained = e.attained || attained;
  else if (is_sup ? c > 0 : c < 0) e = {true, k, attained};
}

/// Whether every left end of one family precedes every right end of another.
template <class T>
bool precedes(const Extreme<T>& sup_left, const Extreme<T>& inf_right) {
  if (!sup_left.any || !inf_right.any) return true;
  const int c = compare(sup_left.key, inf_right.key);
  return c < 0 || (c == 0 && !(sup_left.attained && inf_right.attained));
}

/// One axis over all a ∈ S_l: every A(a) non-empty (and S_l ⊆ X_l), the sup of the left ends,
/// the inf of the right ends.
template <class T>
struct AxisTruth {
  bool ok = true;
  Extreme<T> sup_left, inf_right;
};

namespace detail {

// Side a > r: the states a of `range` (r ≤ range.lo; range.lo == r only as an open end),
// target J, rate k.
template <class T>
void side_above(const T& r, const Ival<T>& range, const Ival<T>& J, int k, AxisTruth<T>& out) {
  if (range.empty()) return;
  if (J.empty()) {
    out.ok = false;
    return;
  }
  const T& p = J.lo;
  const T& q = J.hi;
  // J ∩ (r, a]: left end L0 (lc), right end U0 (uc).
  const bool p_above = p > r;
  const T L0 = p_above ? p : r;
  const bool lc = p_above ? J.lo_closed : false;
  auto nonempty_at = [&](const T& a) {
    T U0 = a;
    bool uc = true;
    if (q < a) {
      U0 = q;
      uc = J.hi_closed;
    } else if (q == a) {
      uc = J.hi_closed;
    }
    return L0 < U0 || (L0 == U0 && lc && uc);
  };
  // Non-empty is monotone in a: check at the lowest state (or just above it).
  const T& alpha = range.lo;
  const bool alpha_attained = range.lo_closed && alpha > r;
  bool nonempty;
  if (alpha_attained) nonempty = nonempty_at(alpha);
  else if (q > alpha) nonempty = L0 <= alpha;
  else nonempty = L0 < q || (L0 == q && lc && J.hi_closed);
  if (!nonempty) {
    out.ok = false;
    return;
  }
  // Right ends: +inf when J reaches down to r, else ln((a − r)/(p − r))/k, increasing in a.
  if (!p_above) {
    take(out.inf_right, Key<T>{Time<T>{true, T(1), k}, 0}, false, false);
  } else {
    const Time<T> t{false, (alpha - r) / (p - r), k};
    take(out.inf_right, Key<T>{t, alpha_attained ? (J.lo_closed ? 1 : 0) : 1}, alpha_attained, false);
  }
  // Left ends: 0 (closed) while a ∈ J, then ln((a − r)/(q − r))/k, increasing in a.
  const T& beta = range.hi;
  if (range.hi_closed) {
    if (q < beta) take(out.sup_left, Key<T>{Time<T>{false, (beta - r) / (q - r), k}, J.hi_closed ? 0 : 1}, true, true);
    else take(out.sup_left, Key<T>{Time<T>{false, T(1), k}, (q == beta && !J.hi_closed) ? 1 : 0}, true, true);
  } else {
    if (q < beta) take(out.sup_left, Key<T>{Time<T>{false, (beta - r) / (q - r), k}, 0}, false, true);
    else take(out.sup_left, Key<T>{Time<T>{false, T(1), k}, 0}, true, true);
  }
}

}  // namespace detail

/// The axis: trajectories towards r from the states S (non-empty), target J = S_j ∩ X, X.
template <class T>
AxisTruth<T> axis_truth(const T& r, const Ival<T>& S, const Ival<T>& Sj, const Ival<T>& X, int k) {
  AxisTruth<T> out;
  if (!S.inside(X)) {
    out.ok = false;
    return out;
  }
  const Ival<T> J = Sj.meet(X);
  // a > r
  Ival<T> above = S;
  if (!(above.lo > r)) {
    above.lo = r;
    above.lo_closed = false;
  }
  detail::side_above(r, above, J, k, out);
  // a < r, mirrored
  Ival<T> below = S.mirrored();
  if (!(below.lo > -r)) {
    below.lo = -r;
    below.lo_closed = false;
  }
  detail::side_above(T(-r), below, J.mirrored(), k, out);
  // a = r: stays at r
  if (S.contains(r)) {
    if (J.empty() || !J.contains(r)) out.ok = false;
    else {
      take(out.sup_left, Key<T>{Time<T>{false, T(1), k}, 0}, true, true);
      take(out.inf_right, Key<T>{Time<T>{true, T(1), k}, 0}, false, false);
    }
  }
  return out;
}

/// Whether the states of all axes meet their targets (Helly: pairwise).
template <class T>
bool axes_consistent(const std::vector<AxisTruth<T>>& axes) {
  for (const auto& a : axes)
    if (!a.ok) return false;
  for (std::size_t l = 0; l < axes.size(); ++l)
    for (std::size_t m = 0; m < axes.size(); ++m)
      if (l != m && !precedes(axes[l].sup_left, axes[m].inf_right)) return false;
  return true;
}

/// A first-order mode of the family (numbers are doubles, read exactly as rationals).
struct Mode {
  std::vector<int> k;                 ///< rates per axis
  std::vector<double> s_lo, s_hi;     ///< S: the box (offsets from r when moving)
  bool s_closed = true, moving = false;
  std::vector<double> x_lo, x_hi;     ///< X_i
  bool x_closed = true;
  std::vector<double> r_lo, r_hi;     ///< R_i
  bool r_closed = true;
  std::size_t n() const { return k.size(); }
};

template <class T>
Ival<T> initial_axis(const Mode& m, std::size_t l, const T& r) {
  Ival<T> s{T(m.s_lo[l]), T(m.s_hi[l]), m.s_closed, m.s_closed};
  return m.moving ? s.shifted(r) : s;
}

template <class T>
AxisTruth<T> pair_axis(const Mode& i, const Mode& j, std::size_t l, const T& ri, const T& rj) {
  const Ival<T> X{T(i.x_lo[l]), T(i.x_hi[l]), i.x_closed, i.x_closed};
  return axis_truth<T>(ri, initial_axis<T>(i, l, ri), initial_axis<T>(j, l, rj), X, i.k[l]);
}

/// (r_i, r_j) ∈ R^ij, exactly (T = Q) or in double.
template <class T>
bool consistent(const Mode& i, const Mode& j, const std::vector<T>& ri, const std::vector<T>& rj) {
  std::vector<AxisTruth<T>> axes;
  for (std::size_t l = 0; l < i.n(); ++l) axes.push_back(pair_axis<T>(i, j, l, ri[l], rj[l]));
  return axes_consistent(axes);
}

inline bool consistent_exact(const Mode& i, const Mode& j, const std::vector<double>& ri, const std::vector<double>& rj) {
  std::vector<Q> qi(ri.begin(), ri.end()), qj(rj.begin(), rj.end());
  return consistent<Q>(i, j, qi, qj);
}

}  // namespace first_order
