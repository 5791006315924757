// Two decisions that need no tube over-approximation of the initial set (docs/reach.md,
// "Verdicts"):
//  - initial_inside: S_i(r_i) ⊆ S_j(r_j) and S_i(r_i) ⊆ X_i, so every state has entered at
//    t = 0 (consistent with t* = 0; the self-loops of modes with fixed initial sets);
//  - exit_witness_box: one initial state, the same for every reference of the boxes, whose
//    trajectory (w ≡ 0) leaves X_i before it can have entered S_j (not consistent).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "consistency_detail.hpp"
#include "internal.hpp"
#include "pair_table.hpp"

namespace switchyard::reach::detail {
namespace {

using boost::numeric::lower;
using boost::numeric::upper;

// One coordinate's range over a set, with whether each end is excluded.
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
};

// Σ_l shift(c, l) r_l over the box, as an interval (nullopt: unbounded with a nonzero term).
std::optional<Interval> shift_over_box(const Eigen::MatrixXd& shift, Eigen::Index c, const Eigen::VectorXd& lo,
                                       const Eigen::VectorXd& hi) {
  Interval s(0.0);
  if (shift.cols() == 0) return s;
  for (Eigen::Index l = 0; l < shift.cols(); ++l) {
    const double a = shift(c, l);
    if (a == 0.0) continue;
    if (!std::isfinite(lo(l)) || !std::isfinite(hi(l))) return std::nullopt;
    s += Interval(a) * Interval(lo(l), hi(l));
  }
  return s;
}

// Per state coordinate, a range containing that coordinate of every point of
// base ⊕ {shift r}, r in [lo, hi]. Endpoints are open only where the set provably excludes them.
std::optional<std::vector<Range>> hull_ranges(const ProductSet& base, const Eigen::MatrixXd& shift,
                                              const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  std::vector<Range> out(static_cast<std::size_t>(base.dim()));
  for (const auto& e : base.blocks()) {
    const auto d = static_cast<Eigen::Index>(e.coords.size());
    for (Eigen::Index l = 0; l < d; ++l) {
      Range& r = out[static_cast<std::size_t>(e.coords[static_cast<std::size_t>(l)])];
      if (const auto* b = std::get_if<Box>(&e.set)) {
        const bool open = b->boundary() == Boundary::Open;
        r = {b->lower()(l), b->upper()(l), open, open};
      } else if (const auto* s = std::get_if<Ball>(&e.set)) {
        // Open ball: every coordinate strictly inside (c − ρ, c + ρ); closed: attained.
        const bool open = s->boundary() == Boundary::Open;
        r = {lower(Interval(s->center()(l)) - Interval(s->radius())), upper(Interval(s->center()(l)) + Interval(s->radius())),
             open, open};
      } else if (const auto* z = std::get_if<Zonotope>(&e.set)) {
        Interval w(z->center()(l));
        for (Eigen::Index j = 0; j < z->num_generators(); ++j) w += Interval(-std::abs(z->generators()(l, j)), std::abs(z->generators()(l, j)));
        r = {lower(w), upper(w), false, false};
      } else {
        return std::nullopt;  // polytope blocks: not needed by any mode here
      }
    }
  }
  for (Eigen::Index c = 0; c < base.dim(); ++c) {
    Range& r = out[static_cast<std::size_t>(c)];
    const auto t = shift_over_box(shift, c, lo, hi);
    if (!t) return std::nullopt;
    if (lower(*t) == 0.0 && upper(*t) == 0.0) continue;
    if (std::isfinite(r.lo)) r.lo = lower(Interval(r.lo) + Interval(lower(*t)));
    if (std::isfinite(r.hi)) r.hi = upper(Interval(r.hi) + Interval(upper(*t)));
    // Rounded outward: the new ends may be reached no longer, but may also be attained.
    if (width(*t) > 0.0) r.lo_open = r.hi_open = false;
  }
  return out;
}

// x ≥ bound for every x of the range (bound an upper bound of the true bound), strictly when
// `strict`: x > bound.
bool above(const Range& r, double bound, bool strict) {
  if (r.lo > bound) return true;
  return r.lo == bound && (!strict || r.lo_open);
}
bool below(const Range& r, double bound, bool strict) {
  if (r.hi < bound) return true;
  return r.hi == bound && (!strict || r.hi_open);
}

// The inner set's Ball block over exactly these coordinates, if any.
const Ball* same_ball(const ProductSet& inner, const std::vector<Eigen::Index>& coords) {
  for (const auto& e : inner.blocks())
    if (e.coords == coords) return std::get_if<Ball>(&e.set);
  return nullptr;
}

// Whether every point of inner ⊕ {inner_shift r_i} (ranges h: its coordinate hull) lies in
// target ⊕ {shift r_j}, for r_i in [ri_lo, ri_hi], r_j in [lo, hi].
bool ranges_inside(const std::vector<Range>& h, const ProductSet& inner, const Eigen::MatrixXd& inner_shift,
                   const Eigen::VectorXd& ri_lo, const Eigen::VectorXd& ri_hi, const ProductSet& target,
                   const Eigen::MatrixXd& shift, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  for (const auto& e : target.blocks()) {
    const auto d = static_cast<Eigen::Index>(e.coords.size());
    std::vector<Interval> t(static_cast<std::size_t>(d), Interval(0.0));
    for (Eigen::Index l = 0; l < d; ++l) {
      const auto s = shift_over_box(shift, e.coords[static_cast<std::size_t>(l)], lo, hi);
      if (!s) return false;
      t[static_cast<std::size_t>(l)] = *s;
    }
    auto range = [&](Eigen::Index l) -> const Range& { return h[static_cast<std::size_t>(e.coords[static_cast<std::size_t>(l)])]; };
    if (const auto* b = std::get_if<Box>(&e.set)) {
      const bool strict = b->boundary() == Boundary::Open;
      for (Eigen::Index l = 0; l < d; ++l) {
        const Interval& tl = t[static_cast<std::size_t>(l)];
        if (std::isfinite(b->lower()(l)) && !above(range(l), upper(Interval(b->lower()(l)) + tl), strict)) return false;
        if (std::isfinite(b->upper()(l)) && !below(range(l), lower(Interval(b->upper()(l)) + tl), strict)) return false;
      }
    } else if (const auto* s = std::get_if<Ball>(&e.set)) {
      if (const auto same = same_ball(inner, e.coords)) {
        // A ball of the inner set over the same coordinates: |c_i + t_i − c − t| + ρ_i vs ρ.
        Interval sq(0.0);
        for (Eigen::Index l = 0; l < d; ++l) {
          const auto ti = shift_over_box(inner_shift, e.coords[static_cast<std::size_t>(l)], ri_lo, ri_hi);
          if (!ti) return false;
          const Interval diff = Interval(same->center()(l)) + *ti - Interval(s->center()(l)) - t[static_cast<std::size_t>(l)];
          sq += boost::numeric::square(diff);
        }
        const double far = upper(boost::numeric::sqrt(sq) + Interval(same->radius()));
        const bool strict = s->boundary() == Boundary::Open && same->boundary() == Boundary::Closed;
        if (far < s->radius() || (far == s->radius() && !strict)) continue;
      }
      // The farthest corner of the range box from the (moving) center, against the radius.
      Interval sq(0.0);
      bool all_open = true;
      for (Eigen::Index l = 0; l < d; ++l) {
        const Range& r = range(l);
        if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return false;
        const Interval c = Interval(s->center()(l)) + t[static_cast<std::size_t>(l)];
        const double dev = std::max(upper(c - Interval(r.lo)), upper(Interval(r.hi) - c));
        sq += boost::numeric::square(Interval(std::max(dev, 0.0)));
        all_open = all_open && r.lo_open && r.hi_open;
      }
      const double far = upper(boost::numeric::sqrt(sq));
      const bool strict = s->boundary() == Boundary::Open && !all_open;
      if (!(far < s->radius() || (far == s->radius() && !strict))) return false;
    } else if (const auto* p = std::get_if<HPolytope>(&e.set)) {
      for (Eigen::Index q = 0; q < p->A().rows(); ++q) {
        Interval sum(0.0);
        bool attained = true;  // the sup is reached only if every maximising end is closed
        for (Eigen::Index l = 0; l < d; ++l) {
          const double a = p->A()(q, l);
          if (a == 0.0) continue;
          const Range& r = range(l);
          const double end = a > 0 ? r.hi : r.lo;
          if (!std::isfinite(end)) return false;
          sum += Interval(a) * (Interval(end) + t[static_cast<std::size_t>(l)]);
          if (a > 0 ? r.hi_open : r.lo_open) attained = false;
        }
        const double sup = upper(sum);
        const bool strict = p->boundary() == Boundary::Open && attained;
        if (!(sup < p->b()(q) || (sup == p->b()(q) && !strict))) return false;
      }
    } else {
      return false;  // zonotope targets: not decided here
    }
  }
  return true;
}

// u's entry for state coordinate c (0 for coordinates the mode does not track).
double tracked_weight(const std::vector<Eigen::Index>& tp, const Eigen::VectorXd& u, Eigen::Index c) {
  const Eigen::Index p = tp[static_cast<std::size_t>(c)];
  return p < 0 ? 0.0 : u(p);
}

// A point of the base set, interior to open blocks, that (nearly) maximises u · y_T; free
// coordinates 0, written to y. False for polytope blocks.
bool base_maximizer(const SetpointMode& from, const std::vector<Eigen::Index>& tp, const Eigen::VectorXd& u,
                    Eigen::VectorXd& y) {
  constexpr double kInside = 1e-9;
  y.setZero(from.state_dim());
  auto weight = [&](Eigen::Index c) { return tracked_weight(tp, u, c); };
  for (const auto& e : from.initial_base.blocks()) {
    const auto d = static_cast<Eigen::Index>(e.coords.size());
    if (const auto* b = std::get_if<Box>(&e.set)) {
      for (Eigen::Index l = 0; l < d; ++l) {
        const double lo = b->lower()(l), hi = b->upper()(l), w = weight(e.coords[static_cast<std::size_t>(l)]);
        double v;
        if (std::isfinite(lo) && std::isfinite(hi)) v = w > 0 ? hi - kInside * (hi - lo) : w < 0 ? lo + kInside * (hi - lo) : lo + 0.5 * (hi - lo);
        else if (std::isfinite(lo)) v = lo + 1.0;
        else if (std::isfinite(hi)) v = hi - 1.0;
        else v = 0.0;
        y(e.coords[static_cast<std::size_t>(l)]) = v;
      }
    } else if (const auto* s = std::get_if<Ball>(&e.set)) {
      // The weights in an aligned stack buffer (the norm is Eigen's, as for a VectorXd): this
      // runs for every sample an exit witness scans, and allocating the vector dominated it.
      constexpr Eigen::Index kStack = 16;
      alignas(16) double stack[kStack];
      Eigen::VectorXd heap;
      double* w = stack;
      if (d > kStack) {
        heap.resize(d);
        w = heap.data();
      }
      for (Eigen::Index l = 0; l < d; ++l) w[l] = weight(e.coords[static_cast<std::size_t>(l)]);
      const double n = Eigen::Map<const Eigen::VectorXd, Eigen::Aligned16>(w, d).norm();
      for (Eigen::Index l = 0; l < d; ++l)
        y(e.coords[static_cast<std::size_t>(l)]) = s->center()(l) + (n > 0 ? s->radius() * (1.0 - kInside) * w[l] / n : 0.0);
    } else if (const auto* z = std::get_if<Zonotope>(&e.set)) {
      Eigen::VectorXd g(d);
      for (Eigen::Index l = 0; l < d; ++l) g(l) = weight(e.coords[static_cast<std::size_t>(l)]);
      const Eigen::VectorXd beta = (z->generators().transpose() * g).cwiseSign() * (1.0 - kInside);
      const Eigen::VectorXd p = z->center() + z->generators() * beta;
      for (Eigen::Index l = 0; l < d; ++l) y(e.coords[static_cast<std::size_t>(l)]) = p(l);
    } else {
      return false;
    }
  }
  return true;
}

// An upper bound of  base + max over y in the base set of u · y_T + (g · r_i at the r_i the
// estimate uses), plus a relative 1e-12 (so that below b it is below every estimate computed in
// exit_witness_box in floating point); +inf when the base set is unbounded in direction u or
// has blocks other than boxes and balls, −inf when the estimate's r_i is unbounded.
double estimate_cap(const SetpointMode& from, const std::vector<Eigen::Index>& tp, const Eigen::VectorXd& u,
                    double base, const Eigen::VectorXd& g, const Eigen::VectorXd& ri_lo, const Eigen::VectorXd& ri_hi) {
  double cap = base, mag = std::abs(base);
  auto weight = [&](Eigen::Index c) { return tracked_weight(tp, u, c); };
  for (const auto& e : from.initial_base.blocks()) {
    const auto d = static_cast<Eigen::Index>(e.coords.size());
    if (const auto* b = std::get_if<Box>(&e.set)) {
      for (Eigen::Index l = 0; l < d; ++l) {
        const double w = weight(e.coords[static_cast<std::size_t>(l)]);
        if (w == 0.0) continue;
        const double v = w > 0 ? w * b->upper()(l) : w * b->lower()(l);
        if (!std::isfinite(v)) return kInf;
        cap += v;
        mag += std::abs(v);
      }
    } else if (const auto* s = std::get_if<Ball>(&e.set)) {
      double sq = 0.0;
      for (Eigen::Index l = 0; l < d; ++l) {
        const double w = weight(e.coords[static_cast<std::size_t>(l)]);
        const double v = w * s->center()(l);
        cap += v;
        mag += std::abs(v);
        sq += w * w;
      }
      const double v = s->radius() * std::sqrt(sq);
      cap += v;
      mag += v;
    } else {
      return kInf;
    }
  }
  // The r_i part as the estimate takes it (the r_i of the box that helps the row least); an
  // unbounded one makes every estimate fail, so nothing can pass.
  for (Eigen::Index l = 0; l < g.size(); ++l) {
    if (g(l) == 0.0) continue;
    const double r = g(l) > 0 ? ri_lo(l) : ri_hi(l);
    if (!std::isfinite(r)) return -kInf;
    const double v = g(l) * r;
    cap += v;
    mag += std::abs(v);
  }
  return cap + 1e-12 * (mag + 1.0);
}

// Σ_l coef_l [lo_l, hi_l] with interval coefficients; zero coefficients skipped.
std::optional<Interval> coef_over_box(const std::vector<Interval>& coef, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  Interval s(0.0);
  for (std::size_t l = 0; l < coef.size(); ++l) {
    if (lower(coef[l]) == 0.0 && upper(coef[l]) == 0.0) continue;
    const auto L = static_cast<Eigen::Index>(l);
    if (!std::isfinite(lo(L)) || !std::isfinite(hi(L))) return std::nullopt;
    s += coef[l] * Interval(lo(L), hi(L));
  }
  return s;
}

// a · M r over the r box, M an interval matrix (mid ± rad), k × m.
std::optional<Interval> map_term(const Eigen::VectorXd& a, const MatrixEnclosure& M, const Eigen::VectorXd& lo,
                                 const Eigen::VectorXd& hi) {
  std::vector<Interval> coef(static_cast<std::size_t>(M.mid.cols()), Interval(0.0));
  for (Eigen::Index l = 0; l < M.mid.cols(); ++l)
    for (Eigen::Index i = 0; i < M.mid.rows(); ++i) {
      if (a(i) == 0.0 || (M.mid(i, l) == 0.0 && M.rad(i, l) == 0.0)) continue;
      coef[static_cast<std::size_t>(l)] +=
          Interval(a(i)) * (Interval(M.mid(i, l)) + Interval(-M.rad(i, l), M.rad(i, l)));
    }
  return coef_over_box(coef, lo, hi);
}

// a · (offset + Φ d) with Φ ∈ [P.mid ± P.rad], d an interval vector.
Interval state_term(const Eigen::VectorXd& a, const ModeTube& tube, const ModeTube::PhiView& P, const std::vector<Interval>& d) {
  Interval s(0.0);
  for (Eigen::Index i = 0; i < tube.k; ++i) {
    if (a(i) == 0.0) continue;
    Interval row(tube.offset(i));
    for (Eigen::Index l = 0; l < tube.k; ++l)
      row += (Interval(P.mid(i, l)) + Interval(-P.rad(i, l), P.rad(i, l))) * d[static_cast<std::size_t>(l)];
    s += Interval(a(i)) * row;
  }
  return s;
}

// The same over segment s: Φ(t) ∈ (1 − σ) P0.mid + σ P1.mid ± phi_seg_extra[s].
Interval segment_state_term(const Eigen::VectorXd& a, const ModeTube& tube, std::size_t s,
                            const std::vector<Interval>& d) {
  const ModeTube::PhiView P0 = tube.phi(s);
  const ModeTube::PhiView P1 = tube.phi(s + 1);
  const auto X = tube.phi_seg_extra[s];
  Interval v0(0.0), v1(0.0), extra(0.0);
  for (Eigen::Index i = 0; i < tube.k; ++i) {
    if (a(i) == 0.0) continue;
    Interval r0(tube.offset(i)), r1(tube.offset(i)), re(0.0);
    for (Eigen::Index l = 0; l < tube.k; ++l) {
      const Interval& dl = d[static_cast<std::size_t>(l)];
      r0 += Interval(P0.mid(i, l)) * dl;
      r1 += Interval(P1.mid(i, l)) * dl;
      re += Interval(X(i, l)) * Interval(boost::numeric::norm(dl));
    }
    v0 += Interval(a(i)) * r0;
    v1 += Interval(a(i)) * r1;
    extra += Interval(std::abs(a(i))) * re;
  }
  const double e = upper(extra);
  return hull(v0, v1) + Interval(-e, e);
}

Eigen::VectorXd representative(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  Eigen::VectorXd r(lo.size());
  for (Eigen::Index l = 0; l < lo.size(); ++l)
    r(l) = std::isfinite(lo(l)) && std::isfinite(hi(l)) ? lo(l) + 0.5 * (hi(l) - lo(l)) : std::clamp(0.0, lo(l), hi(l));
  return r;
}

}  // namespace

bool initial_inside(const SetpointMode& from, const SetpointMode& to, const Eigen::VectorXd& ri_lo,
                    const Eigen::VectorXd& ri_hi, const Eigen::VectorXd& rj_lo, const Eigen::VectorXd& rj_hi) {
  const auto h = hull_ranges(from.initial_base, from.initial_shift, ri_lo, ri_hi);
  if (!h) return false;
  const Eigen::MatrixXd no_shift(from.state_dim(), 0);
  const Eigen::VectorXd none(0);
  return ranges_inside(*h, from.initial_base, from.initial_shift, ri_lo, ri_hi, from.constraints, no_shift, none, none) &&
         ranges_inside(*h, from.initial_base, from.initial_shift, ri_lo, ri_hi, to.initial_base, to.initial_shift, rj_lo,
                       rj_hi);
}

std::optional<ProductSet> outside_part(const SetpointMode& from, const SetpointMode& to, const Eigen::VectorXd& ri_lo,
                                       const Eigen::VectorXd& ri_hi, const Eigen::VectorXd& rj_lo,
                                       const Eigen::VectorXd& rj_hi, std::string& note) {
  const auto h = hull_ranges(from.initial_base, from.initial_shift, ri_lo, ri_hi);
  if (!h) return std::nullopt;
  const Eigen::MatrixXd no_shift(from.state_dim(), 0);
  const Eigen::VectorXd none(0);
  if (!ranges_inside(*h, from.initial_base, from.initial_shift, ri_lo, ri_hi, from.constraints, no_shift, none, none))
    return std::nullopt;
  // Exactly one (coordinate, side) of one Box block of S_j may be crossed; every other block
  // must contain S_i.
  std::optional<std::pair<Eigen::Index, bool>> cut;  // (state coordinate, upper side?)
  double bound = 0.0;
  for (const auto& e : to.initial_base.blocks()) {
    ProductSet one(to.initial_base.dim());
    one.add(e.coords, e.set);
    if (ranges_inside(*h, from.initial_base, from.initial_shift, ri_lo, ri_hi, one, to.initial_shift, rj_lo, rj_hi))
      continue;
    const auto* b = std::get_if<Box>(&e.set);
    if (!b) return std::nullopt;
    for (std::size_t l = 0; l < e.coords.size(); ++l) {
      const Eigen::Index c = e.coords[l];
      const auto L = static_cast<Eigen::Index>(l);
      if (to.initial_shift.cols() && to.initial_shift.row(c).cwiseAbs().maxCoeff() != 0.0) return std::nullopt;
      if (from.initial_shift.cols() && from.initial_shift.row(c).cwiseAbs().maxCoeff() != 0.0) return std::nullopt;
      const Range& r = (*h)[static_cast<std::size_t>(c)];
      const bool strict = b->boundary() == Boundary::Open;
      const bool lo_ok = !std::isfinite(b->lower()(L)) || above(r, b->lower()(L), strict);
      const bool hi_ok = !std::isfinite(b->upper()(L)) || below(r, b->upper()(L), strict);
      if (lo_ok && hi_ok) continue;
      if (cut || (!lo_ok && !hi_ok)) return std::nullopt;
      cut = std::make_pair(c, !hi_ok);
      bound = hi_ok ? b->lower()(L) : b->upper()(L);
    }
  }
  if (!cut) return std::nullopt;  // (S_i inside S_j: initial_inside decides that)
  // S_i \ S_j ⊆ S_i with coordinate c beyond the bound: replace c's range in S_i's Box block by
  // the closed range on the far side (closing the block only adds states).
  const auto [c, upper_side] = *cut;
  ProductSet rest(from.initial_base.dim());
  bool replaced = false;
  for (const auto& e : from.initial_base.blocks()) {
    const auto it = std::find(e.coords.begin(), e.coords.end(), c);
    const auto* b = std::get_if<Box>(&e.set);
    if (it == e.coords.end()) {
      rest.add(e.coords, e.set);
      continue;
    }
    if (!b) return std::nullopt;
    const auto L = static_cast<Eigen::Index>(it - e.coords.begin());
    Eigen::VectorXd lo = b->lower(), hi = b->upper();
    if (upper_side) lo(L) = std::max(lo(L), bound);
    else hi(L) = std::min(hi(L), bound);
    if (!(lo(L) <= hi(L))) return std::nullopt;
    rest.add(e.coords, Box(lo, hi, Boundary::Closed));
    replaced = true;
  }
  if (!replaced) return std::nullopt;
  note = fmt::format("the states of S_{0} already in S_{1} have entered at t = 0; the tube starts from the rest, "
                     "{2} {3} {4:.6g} (closed)",
                     from.name, to.name, coord_name(from, c), upper_side ? ">=" : "<=", bound);
  return rest;
}

std::optional<ExitWitness> exit_witness_box(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                                            const PairTable& table, const Eigen::VectorXd& ri_lo,
                                            const Eigen::VectorXd& ri_hi, const Eigen::VectorXd& rj_lo,
                                            const Eigen::VectorXd& rj_hi, std::size_t first_sample,
                                            std::size_t max_samples) {
  if (!tube.zero_disturbance_admissible || table.xout_a.empty() || tube.size() < 2) return std::nullopt;
  const auto tp = tracked_position(from);
  const std::size_t last = std::min(tube.size() - 1, first_sample + max_samples);
  // Outside closure(S_j(r_j)) on segment s, for every r_i, r_j of the boxes.
  auto outside_target = [&](std::size_t s, const std::vector<Interval>& d) {
    const MatrixEnclosure M = tube.segment_map(s);
    for (std::size_t q = 0; q < table.out_a.size(); ++q) {
      const auto mt = map_term(table.out_a[q], M, ri_lo, ri_hi);
      if (!mt) continue;
      std::vector<Interval> cj;
      for (Eigen::Index l = 0; l < table.out_ar[q].size(); ++l) cj.emplace_back(table.out_ar[q](l));
      const auto jt = coef_over_box(cj, rj_lo, rj_hi);
      if (!jt) continue;
      if (lower(segment_state_term(table.out_a[q], tube, s, d) + *mt + *jt) > table.out_b[q]) return true;
    }
    return false;
  };
  Eigen::VectorXd u0(tube.k), u(tube.k), g(tube.m), yT(tube.k), y(from.state_dim());
  Eigen::MatrixXd map_mid(tube.k, tube.m);
  for (std::size_t q = 0; q < table.xout_a.size(); ++q) {
    const Eigen::VectorXd& a = table.xout_a[q];
    int attempts = 0;
    for (std::size_t k = std::max<std::size_t>(first_sample, 1); k <= last && attempts < 3; ++k) {
      // Cheap estimate first (double): the best initial state for this row at t_k. Candidate
      // directions: the row's own (Φ_kᵀ a), and the same tilted towards each outer row of S_j
      // so that coordinates the row does not care about keep the state away from S_j.
      // (Workspace vectors: this estimate runs for up to thousands of samples per row.)
      const ModeTube::PhiView P = tube.phi(k);
      u0.noalias() = P.mid.transpose() * a;
      const double scale = u0.cwiseAbs().maxCoeff();
      if (!(scale > 0)) continue;
      // The row's coefficients on r_i: a · M(t_k) with M.mid = E + Φ_k.mid S (as point_map).
      map_mid.noalias() = P.mid * tube.S;
      map_mid += tube.E;
      g.noalias() = map_mid.transpose() * a;
      // Every candidate below puts y in the base set, so its estimate u0 · (y_T − offset) + ...
      // is at most the same sum with the base set's support in direction u0: when that bound is
      // clearly below the row's b (a relative 1e-12 margin, far above the rounding of either
      // sum), no candidate can pass and the sample is skipped without computing them.
      if (const double cap = estimate_cap(from, tp, u0, a.dot(tube.offset) - u0.dot(tube.offset), g, ri_lo, ri_hi);
          cap < table.xout_b[q])
        continue;
      bool found = false;
      for (std::size_t c = 0; c <= table.out_a.size() && !found; ++c) {
        u = u0;
        for (Eigen::Index i = 0; i < u.size(); ++i)
          if (std::abs(u(i)) < 1e-9 * scale) u(i) = 0.0;
        if (c > 0) u += (1e-6 * scale / std::max(table.out_a[c - 1].cwiseAbs().maxCoeff(), 1e-300)) * table.out_a[c - 1];
        if (!base_maximizer(from, tp, u, y)) return std::nullopt;
        for (Eigen::Index i = 0; i < tube.k; ++i) yT(i) = y(from.tracked[static_cast<std::size_t>(i)]);
        double est = a.dot(tube.offset) + u0.dot(yT - tube.offset);
        bool bounded = true;
        for (Eigen::Index l = 0; l < g.size(); ++l) {
          if (g(l) == 0.0) continue;
          const double v = g(l) > 0 ? ri_lo(l) : ri_hi(l);
          if (!std::isfinite(v)) bounded = false; else est += g(l) * v;
        }
        if (!bounded || !(est > table.xout_b[q])) continue;
        // Would it be outside S_j at t = 0 (estimate)? Otherwise try the next direction.
        bool out0 = false;
        for (std::size_t qj = 0; qj < table.out_a.size() && !out0; ++qj) {
          double v = table.out_a[qj].dot(yT);
          for (Eigen::Index l = 0; l < table.out_ar[qj].size(); ++l) {
            const double ar = table.out_ar[qj](l);
            if (ar != 0.0) v += ar * (ar > 0 ? rj_lo(l) : rj_hi(l));
          }
          out0 = v > table.out_b[qj];
        }
        found = out0;
      }
      if (!found) continue;
      ++attempts;
      // Proof, in intervals: y in the base set, the trajectory outside X_i at t_k and outside
      // S_j on every segment of [0, t_k].
      if (!contains(from.initial_base, y).holds()) continue;
      const MatrixEnclosure M = tube.point_map(k);
      std::vector<Interval> d(static_cast<std::size_t>(tube.k));
      for (Eigen::Index i = 0; i < tube.k; ++i) d[static_cast<std::size_t>(i)] = Interval(yT(i)) - Interval(tube.offset(i));
      const auto mt = map_term(a, M, ri_lo, ri_hi);
      if (!mt || !(lower(state_term(a, tube, P, d) + *mt) > table.xout_b[q])) continue;
      bool never_entered = true;
      for (std::size_t s = 0; s < k && never_entered; ++s) never_entered = outside_target(s, d);
      if (!never_entered) continue;
      ExitWitness w;
      w.x0 = y + from.initial_shift * representative(ri_lo, ri_hi);
      w.row = q;
      w.time = tube.times[k];
      w.excess = lower(state_term(a, tube, P, d) + *mt) - table.xout_b[q];
      w.reason = fmt::format(
          "with w = 0 admissible, the trajectory from the initial state y + shift r_{0} (y = [{1}], the same y for "
          "every r_{0} considered) leaves X_{0} by t = {2:.4g} s (outer row {3}) and stays outside the closure of "
          "S_{4}(r_{4}) on [0, {2:.4g}] s",
          from.name, fmt::join(y.data(), y.data() + y.size(), ", "), tube.times[k], q, to.name);
      return w;
    }
  }
  return std::nullopt;
}

}  // namespace switchyard::reach::detail
