#pragma once
// Evaluating rows: the one place that sums a row's terms. docs/reach.md, "The layers".
//
// A row of the pair engine is   α·r_i + d_i·|r_i − o| + β·r_j + d_j·|r_j|  <=  rhs  (< when
// strict), d_i, d_j ≥ 0, o the tube's reference origin. LinearRows store it whole; SampledRows
// store it in two parts, the tube part [α | d | κ] per sample (κ the constant) and the target
// part [β | d_j] per row. Every question the engine asks of a row is one of
//   - an upper bound at a point (r_i, r_j)            linear_upper, tube_upper + target_upper
//   - an upper bound over a box of (r_i, r_j)         BoxUpper
//   - a lower bound over a box of (r_i, r_j)          BoxLower
//   - a lower bound of an entry row over a block of samples (DirectionRows::blocks), at a point
//     or over a box                                  FailingBlocks
// and each is answered here, with its sums in one fixed order, so that two callers asking the
// same question get the same bits (the fast paths' bit-identity tests rely on it). Each sum is
// a sound bound only inside the rounding scope it names (RoundUpward for upper bounds,
// RoundDownward for lower ones), set once by the caller around a whole scan: a scope per row
// would cost more than the row.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include <switchyard/sets/interval.hpp>

#include "pair_table.hpp"
#include "row_order.hpp"

namespace switchyard::reach::detail {

/// Whether the value v of a row satisfies it: v <= rhs, or v < rhs for a strict row. NaN fails.
inline bool satisfies(double v, double rhs, bool strict) { return strict ? v < rhs : v <= rhs; }

/// One row of LinearRows by name: [α (mi) | d_i (mi) | β (mj) | d_j (mj)].
struct LinearRow {
  const double* c;
  Eigen::Index mi, mj;
  double rhs;
  bool strict;
  const double* alpha() const { return c; }
  const double* d_i() const { return c + mi; }
  const double* beta() const { return c + 2 * mi; }
  const double* d_j() const { return c + 2 * mi + mj; }
};
inline LinearRow row_of(const LinearRows& L, Eigen::Index q) {
  return {L.coef.data() + q * L.coef.cols(), L.mi, L.mj, L.rhs(q), L.strict[static_cast<std::size_t>(q)] != 0};
}

/// The tube part of a sampled row at one sample by name: [α (mi) | d (mi) | κ].
struct TubePart {
  const double* c;
  Eigen::Index mi;
  const double* alpha() const { return c; }
  const double* d() const { return c + mi; }
  double kappa() const { return c[2 * mi]; }
};
/// The target part of a sampled row by name: [β (mj) | d_j (mj)].
struct TargetPart {
  const double* c;
  Eigen::Index mj;
  const double* beta() const { return c; }
  const double* d_j() const { return c + mj; }
};
inline TubePart tube_part(const SampledRows& R, std::size_t s, Eigen::Index q) { return {R.tube(s, q), R.mi}; }
inline TargetPart target_part(const SampledRows& R, Eigen::Index q) { return {R.target_row(q), R.mj}; }

/// A block's summary of a direction row (DirectionRows::blocks) by name: over the samples of the
/// block, α ≥ alpha_min, α ≤ alpha_max, d ≥ d_min, κ ≥ kappa_min.
struct BlockPart {
  const double* c;
  Eigen::Index mi;
  double alpha_min(Eigen::Index l) const { return c[l]; }
  double alpha_max(Eigen::Index l) const { return c[mi + l]; }
  double d_min(Eigen::Index l) const { return c[2 * mi + l]; }
  double kappa_min() const { return c[3 * mi]; }
};
inline BlockPart block_part(const SampledRows& R, std::size_t k, Eigen::Index q) {
  return {R.dirs[static_cast<std::size_t>(q)]->block(k), R.mi};
}

// ---- upper bound at a point ------------------------------------------------------------------

/// s + Σ_l (α_l f_l + d_l f_{mi+l}) for the r_i terms f = [r_i | |r_i − o|]: the r_i half of
/// every point evaluation, in this order.
inline double add_ri_terms(double s, const double* alpha, const double* d, const double* f, Eigen::Index mi) {
  for (Eigen::Index l = 0; l < mi; ++l) s += alpha[l] * f[l] + d[l] * f[mi + l];
  return s;
}
/// s + Σ_l (β_l g_l + d_l g_{mj+l}) for the r_j terms g = [r_j | |r_j|]: the r_j half.
inline double add_rj_terms(double s, const double* beta, const double* dj, const double* g, Eigen::Index mj) {
  for (Eigen::Index l = 0; l < mj; ++l) s += beta[l] * g[l] + dj[l] * g[mj + l];
  return s;
}

/// The r_i terms of a point, f = [r_i | |r_i − o|] (o = 0 when origin is empty): inside
/// RoundUpward, |r_i − o| is rounded up.
inline void ri_terms(const Eigen::VectorXd& origin, const double* ri, Eigen::Index mi, double* f) {
  const double* o = origin.size() ? origin.data() : nullptr;
  for (Eigen::Index l = 0; l < mi; ++l) {
    const double ol = o ? o[l] : 0.0;
    f[l] = ri[l];
    f[mi + l] = std::max(ri[l] - ol, ol - ri[l]);
  }
}
/// The r_j terms of a point, g = [r_j | |r_j|] (exact); zeros when rj is null.
inline void rj_terms(const double* rj, Eigen::Index mj, double* g) {
  for (Eigen::Index l = 0; l < mj; ++l) {
    g[l] = rj ? rj[l] : 0.0;
    g[mj + l] = rj ? std::abs(rj[l]) : 0.0;
  }
}

/// The upper bounds at a point, from its terms f (r_i) and g (r_j). Inside RoundUpward. A linear
/// row in two steps (its r_i part, then the row from it: for many r_j at one r_i) is the same
/// sum as in one.
inline double linear_ri_part(const LinearRow& r, const double* f) { return add_ri_terms(0.0, r.alpha(), r.d_i(), f, r.mi); }
inline double linear_upper_from(const LinearRow& r, double ri_part, const double* g) {
  return add_rj_terms(ri_part, r.beta(), r.d_j(), g, r.mj);
}
inline double linear_upper(const LinearRow& r, const double* f, const double* g) {
  return linear_upper_from(r, linear_ri_part(r, f), g);
}
/// A sampled row's tube part at one sample (with κ), and its target part (the same at every
/// sample); the row's value is their sum.
inline double tube_upper(const TubePart& p, const double* f) { return add_ri_terms(0.0, p.alpha(), p.d(), f, p.mi) + p.kappa(); }
inline double target_upper(const TargetPart& p, const double* g) { return add_rj_terms(0.0, p.beta(), p.d_j(), g, p.mj); }

/// A point's terms, f and g in one array, computed once; the upper bounds of rows at the
/// point from them. Inside RoundUpward.
class PointTerms {
 public:
  /// rj may be null (r_j terms zero: the X_i rows, whose r_j coefficients are zero); origin
  /// may be empty (o = 0). Preconditions: sizes mi, mj; every row evaluated has this origin.
  PointTerms(Eigen::Index mi, Eigen::Index mj, const Eigen::VectorXd& origin, const double* ri, const double* rj)
      : mi_(mi), mj_(mj) {
    f_ = stack_;
    if (2 * (mi_ + mj_) > kStack) {
      heap_.resize(static_cast<std::size_t>(2 * (mi_ + mj_)));
      f_ = heap_.data();
    }
    ri_terms(origin, ri, mi_, f_);
    rj_terms(rj, mj_, f_ + 2 * mi_);
  }
  PointTerms(const PointTerms&) = delete;
  PointTerms& operator=(const PointTerms&) = delete;
  const double* f() const { return f_; }
  const double* g() const { return f_ + 2 * mi_; }
  bool holds(const LinearRow& r) const { return satisfies(linear_upper(r, f(), g()), r.rhs, r.strict); }
  bool holds(const LinearRows& L, Eigen::Index q) const { return holds(row_of(L, q)); }
  double target_upper(const TargetPart& p) const { return detail::target_upper(p, g()); }
  /// Row q of R at sample s, given its target_upper.
  bool holds(const SampledRows& R, std::size_t s, Eigen::Index q, double target) const {
    return satisfies(tube_upper(tube_part(R, s, q), f()) + target, R.b(q), R.strict[static_cast<std::size_t>(q)] != 0);
  }

 private:
  static constexpr Eigen::Index kStack = 64;
  Eigen::Index mi_, mj_;
  double stack_[kStack];
  std::vector<double> heap_;
  double* f_;
};

/// The target_upper of every row of R at one point (a few dozen: on the stack).
class TargetUppers {
 public:
  TargetUppers(const PointTerms& pt, const SampledRows& R) {
    const auto n = static_cast<std::size_t>(R.rows());
    p_ = n <= kStack ? stack_ : (heap_.resize(n), heap_.data());
    for (std::size_t q = 0; q < n; ++q) p_[q] = pt.target_upper(target_part(R, static_cast<Eigen::Index>(q)));
  }
  TargetUppers(const TargetUppers&) = delete;
  TargetUppers& operator=(const TargetUppers&) = delete;
  double operator[](Eigen::Index q) const { return p_[q]; }

 private:
  static constexpr std::size_t kStack = 96;
  double stack_[kStack];
  std::vector<double> heap_;
  double* p_;
};

// ---- bounds over a box ---------------------------------------------------------------------

/// A box of reference pairs: r_i ∈ [lo_i, hi_i], r_j ∈ [lo_j, hi_j] (ends may be infinite).
struct RefBox {
  Eigen::VectorXd lo_i, hi_i, lo_j, hi_j;
  bool finite() const { return lo_i.allFinite() && hi_i.allFinite() && lo_j.allFinite() && hi_j.allFinite(); }
};

/// The largest value of c x + d |x − o| (d ≥ 0) over [lo, hi]: it is convex in x, so at an end;
/// infinite ends give ±inf by the sign of the slope there (0 when it is flat).
inline double term_max(double c, double d, double lo, double hi, double o = 0.0) {
  auto at = [&](double x) -> double {
    if (std::isinf(x)) {
      const double coef = (x > 0 ? c : -c) + d;
      if (coef > 0) return std::numeric_limits<double>::infinity();
      if (coef < 0) return -std::numeric_limits<double>::infinity();
      return 0.0;
    }
    return c * x + d * std::max(x - o, o - x);
  };
  return std::max(at(lo), at(hi));
}

/// The smallest value of c x + d |x − o| (d ≥ 0) over a finite [lo, hi]: at an end or at the
/// kink.
inline double term_min(double c, double d, double lo, double hi, double o) {
  auto at = [&](double x) { return c * x + d * std::max(x - o, o - x); };
  return std::min({at(lo), at(hi), at(std::clamp(o, lo, hi))});
}

/// Upper bounds of rows over a box, from the term maxima per coordinate. The box's ends and
/// their distances |x − o| are computed once, so each row is the same sums, in the same order,
/// whoever asks; unbounded ends take term_max itself. An upper bound inside RoundUpward (the
/// scans); face_limit runs the same sums in round-to-nearest for a proposal that a scan then
/// verifies. `skip` leaves out one coordinate of (r_i, r_j) (index mi + l for r_j's l).
class BoxUpper {
 public:
  /// origin: the rows' reference origin (every row of one table has the tube's).
  BoxUpper(const RefBox& b, const Eigen::VectorXd& origin) : mi_(b.lo_i.size()), mj_(b.lo_j.size()) {
    const Eigen::Index n = mi_ + mj_;
    lo_.resize(static_cast<std::size_t>(n));
    hi_ = alo_ = ahi_ = o_ = lo_;
    finite_ = true;
    for (Eigen::Index l = 0; l < n; ++l) {
      const bool on_i = l < mi_;
      const double lo = on_i ? b.lo_i(l) : b.lo_j(l - mi_), hi = on_i ? b.hi_i(l) : b.hi_j(l - mi_);
      const double o = on_i ? origin(l) : 0.0;
      const auto u = static_cast<std::size_t>(l);
      lo_[u] = lo;
      hi_[u] = hi;
      o_[u] = o;
      alo_[u] = std::max(lo - o, o - lo);
      ahi_[u] = std::max(hi - o, o - hi);
      finite_ = finite_ && std::isfinite(lo) && std::isfinite(hi);
    }
  }
  /// Σ over the row's terms but `skip`.
  double linear(const LinearRow& r, Eigen::Index skip = -1) const {
    double s = 0.0;
    for (Eigen::Index l = 0; l < mi_; ++l)
      if (l != skip) s += term(r.alpha()[l], r.d_i()[l], l);
    for (Eigen::Index l = 0; l < mj_; ++l)
      if (mi_ + l != skip) s += term(r.beta()[l], r.d_j()[l], mi_ + l);
    return s;
  }
  bool holds(const LinearRow& r) const {
    const double s = linear(r);
    return !std::isnan(s) && satisfies(s, r.rhs, r.strict);
  }
  bool holds(const LinearRows& L, Eigen::Index q) const { return holds(row_of(L, q)); }
  /// Σ of the tube part's terms (over r_i) but `skip`, and κ.
  double tube(const TubePart& p, Eigen::Index skip = -1) const {
    double v = 0.0;
    for (Eigen::Index l = 0; l < mi_; ++l)
      if (l != skip) v += term(p.alpha()[l], p.d()[l], l);
    return v + p.kappa();
  }
  /// Σ of the target part's terms (over r_j) but `skip` (the same at every sample).
  double target(const TargetPart& p, Eigen::Index skip = -1) const {
    double v = 0.0;
    for (Eigen::Index l = 0; l < mj_; ++l)
      if (mi_ + l != skip) v += term(p.beta()[l], p.d_j()[l], mi_ + l);
    return v;
  }
  /// Row q of R at sample s, given its target().
  bool holds(const SampledRows& R, std::size_t s, Eigen::Index q, double target_sum) const {
    const double v = tube(tube_part(R, s, q)) + target_sum;
    return !std::isnan(v) && satisfies(v, R.b(q), R.strict[static_cast<std::size_t>(q)] != 0);
  }

 private:
  double term(double c, double d, Eigen::Index l) const {
    const auto u = static_cast<std::size_t>(l);
    if (!finite_) return term_max(c, d, lo_[u], hi_[u], o_[u]);
    return std::max(c * lo_[u] + d * alo_[u], c * hi_[u] + d * ahi_[u]);
  }
  Eigen::Index mi_, mj_;
  std::vector<double> lo_, hi_, alo_, ahi_, o_;
  bool finite_;
};

/// Lower bounds of rows over a finite box, from the term minima per coordinate (term_min), in
/// the same order as BoxUpper. Inside RoundDownward.
class BoxLower {
 public:
  BoxLower(const RefBox& b, const Eigen::VectorXd& origin) : b_(b), o_(origin) {}
  double linear(const LinearRow& r) const {
    double s = 0.0;
    for (Eigen::Index l = 0; l < r.mi; ++l) s += term_min(r.alpha()[l], r.d_i()[l], b_.lo_i(l), b_.hi_i(l), o_(l));
    for (Eigen::Index l = 0; l < r.mj; ++l) s += term_min(r.beta()[l], r.d_j()[l], b_.lo_j(l), b_.hi_j(l), 0.0);
    return s;
  }
  /// Whether the row may hold somewhere in the box (NaN: it may).
  bool may_hold(const LinearRow& r) const { return !(linear(r) > r.rhs); }
  double tube(const TubePart& p) const {
    double v = 0.0;
    for (Eigen::Index l = 0; l < p.mi; ++l) v += term_min(p.alpha()[l], p.d()[l], b_.lo_i(l), b_.hi_i(l), o_(l));
    return v + p.kappa();
  }
  double target(const TargetPart& p) const {
    double v = 0.0;
    for (Eigen::Index l = 0; l < p.mj; ++l) v += term_min(p.beta()[l], p.d_j()[l], b_.lo_j(l), b_.hi_j(l), 0.0);
    return v;
  }

 private:
  const RefBox& b_;
  const Eigen::VectorXd& o_;
};

// ---- lower bounds over blocks of samples: block skipping -----------------------------------

/// Which lower bound a block test proves. At every sample of a failing block some entry row's
/// value exceeds its bound
///   - Somewhere: at some point of the box (its maximum over the box does): a box test, which
///     needs the row to hold on the whole box, cannot pass there;
///   - Everywhere: at every point of the box: no point test inside the box can pass there.
/// For a box of one point both say the same.
enum class BlockFailure { Somewhere, Everywhere };

/// Whether entry row q provably fails at every sample of block k (DirectionRows::blocks), for
/// an r_i range (set_ri) and a bound of the target terms (set_target). Per coordinate, at each
/// x, α_s x ≥ min(α_min x, α_max x) and d_s |x − o| ≥ d_min |x − o| (d ≥ 0) at every sample of
/// the block; that piecewise-linear lower bound is taken at the range's ends (Somewhere: the
/// larger; Everywhere: the smallest of the ends and the breakpoints o and 0 inside), rounded
/// down, plus κ_min, and compared with b − (the target bound), rounded up. A scan passes such
/// blocks: its answers are those of scanning every sample (tests/graph/test_fast_paths.cpp).
class FailingBlocks {
 public:
  FailingBlocks(const SampledRows& in, BlockFailure which) : in_(in), which_(which) {}
  /// r_i ∈ [lo, hi] (finite; lo = hi for a point). Sets its own rounding.
  void set_ri(const double* lo, const double* hi) {
    const Eigen::Index mi = in_.mi;
    x_.resize(4 * static_cast<std::size_t>(mi));
    ax_.resize(x_.size());
    RoundDownward down;
    for (Eigen::Index l = 0; l < mi; ++l) {
      const double o = in_.ri_origin(l);
      const double pts[4] = {lo[l], hi[l], std::clamp(o, lo[l], hi[l]), std::clamp(0.0, lo[l], hi[l])};
      for (std::size_t p = 0; p < 4; ++p) {
        x_[4 * static_cast<std::size_t>(l) + p] = pts[p];
        ax_[4 * static_cast<std::size_t>(l) + p] = std::max(pts[p] - o, o - pts[p]);  // below |x − o|
      }
    }
  }
  /// target_low(q): a lower bound of row q's target terms in the sense of `which` (their value
  /// at the point, their maximum over the r_j box, or their minimum), called inside
  /// RoundDownward. Sets its own rounding.
  template <class TargetLow>
  void set_target(TargetLow&& target_low) {
    const Eigen::Index n = in_.rows();
    fail_above_.resize(static_cast<std::size_t>(n));
    {
      RoundDownward down;
      for (Eigen::Index q = 0; q < n; ++q) fail_above_[static_cast<std::size_t>(q)] = target_low(q);
    }
    RoundUpward up;
    for (Eigen::Index q = 0; q < n; ++q)
      fail_above_[static_cast<std::size_t>(q)] = in_.b(q) - fail_above_[static_cast<std::size_t>(q)];
  }
  /// A lower bound of row q's tube terms over block k (every sample of it, and the r_i range in
  /// the sense of `which`). Inside RoundDownward.
  double tube_lower(std::size_t k, Eigen::Index q) const {
    const BlockPart B = block_part(in_, k, q);
    double v = 0.0;
    for (Eigen::Index l = 0; l < B.mi; ++l) {
      const double* x = x_.data() + 4 * static_cast<std::size_t>(l);
      const double* a = ax_.data() + 4 * static_cast<std::size_t>(l);
      auto h = [&](std::size_t p) { return std::min(B.alpha_min(l) * x[p], B.alpha_max(l) * x[p]) + B.d_min(l) * a[p]; };
      v += which_ == BlockFailure::Somewhere ? std::max(h(0), h(1)) : std::min({h(0), h(1), h(2), h(3)});
    }
    return v + B.kappa_min();
  }
  /// Whether a tube_lower of row q exceeds what the row allows (NaN: not shown).
  bool fails(double tube_low, Eigen::Index q) const { return tube_low > fail_above_[static_cast<std::size_t>(q)]; }
  /// tube_lower and fails in one (sets its rounding).
  bool fails(std::size_t k, Eigen::Index q) const {
    RoundDownward down;
    return fails(tube_lower(k, q), q);
  }

 private:
  const SampledRows& in_;
  BlockFailure which_;
  std::vector<double> x_, ax_;  // per r_i coordinate: lo, hi, clamp(o), clamp(0), and |x − o| below
  std::vector<double> fail_above_;
};

/// Block skipping, the one loop step every scan of entry rows shares: when sample s opens a
/// block of DirectionRows::kBlock samples (or is where the scan starts) and some row fails on
/// the whole block (fails(k, q), tried in row order), s moves to the block's last sample and
/// the answer is true (the caller continues with the next sample). Off when `enabled` is false
/// (FastPaths::block_skipping, or a box the blocks cannot serve).
template <class Fails>
bool pass_failing_block(std::size_t& s, std::size_t start, std::size_t samples, Eigen::Index rows, Eigen::Index& first,
                        bool enabled, Fails&& fails) {
  constexpr std::size_t kB = DirectionRows::kBlock;
  if (!enabled || rows == 0 || (s % kB != 0 && s != start)) return false;
  const std::size_t k = s / kB;
  if (!some_row(rows, first, [&](Eigen::Index q) { return fails(k, q); })) return false;
  s = std::min(samples, (k + 1) * kB) - 1;
  return true;
}

}  // namespace switchyard::reach::detail
