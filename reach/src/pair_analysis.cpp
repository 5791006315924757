// analyse_pair: R^ij over R_i × R_j and the product decision, as named steps that each end in
// a Finding, turned into the result in one place (result). docs/reach.md, "R^ij".
#include <switchyard/reach/pair_analysis.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "box_invariance.hpp"
#include "box_scan.hpp"
#include "consistency_detail.hpp"
#include "explain_detail.hpp"
#include "fast_paths.hpp"
#include "inner_box.hpp"
#include "internal.hpp"
#include "pair_table.hpp"
#include "rij_search.hpp"

namespace switchyard::reach {
namespace {

using detail::kInf;
using detail::PairSearch;
using detail::PairTable;
using detail::RefBox;

RefBox ref_box(const Box& bi, const Box& bj) { return {bi.lower(), bi.upper(), bj.lower(), bj.upper()}; }

detail::RefRange ref_range(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::Index mi, Eigen::Index mj) {
  return {lo.head(mi), hi.head(mi), lo.tail(mj), hi.tail(mj)};
}

// Shrinks an open reference box to a closed one strictly inside (a tiny relative margin), so
// boxes we report as consistent contain only admissible references.
Box closed_inside(const Box& b) {
  if (b.boundary() == Boundary::Closed) return b;
  Eigen::VectorXd lo = b.lower(), hi = b.upper();
  for (Eigen::Index l = 0; l < lo.size(); ++l) {
    if (std::isfinite(lo(l))) lo(l) = std::nextafter(lo(l), kInf);
    if (std::isfinite(hi(l))) hi(l) = std::nextafter(hi(l), -kInf);
  }
  return Box(lo, hi);
}

std::string box_str(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  std::string s;
  for (Eigen::Index l = 0; l < lo.size(); ++l) s += fmt::format("{}[{:.6g}, {:.6g}]", l ? " x " : "", lo(l), hi(l));
  return s;
}

std::string vec_str(const Eigen::VectorXd& v) {
  return fmt::format("({})", fmt::join(v.data(), v.data() + v.size(), ", "));
}

// What one step of analyse_pair decided. A product's entry bounds come from the box scan that
// proved it; a split table (states already in S_j set aside) adds its note and clears
// inside_at_t_star.
struct Finding {
  Finding(Consistency v, ProductShape s, std::string why = {}) : verdict(v), shape(s), reason(std::move(why)) {}
  Consistency verdict = Consistency::Unknown;
  ProductShape shape = ProductShape::Unknown;
  std::string reason;
  Explanation explanation;
  std::optional<Eigen::VectorXd> witness;
  std::optional<Box> from_refs, to_refs;
  std::optional<std::pair<Box, Box>> largest_product;
  double entry_lower = 0.0, entry_upper = 0.0;
  const PairTable* split = nullptr;  ///< the table, when its split note applies
};

// The one place a PairAnalysis is filled.
PairAnalysis result(Finding f) {
  PairAnalysis pa;
  pa.verdict = f.verdict;
  pa.shape = f.shape;
  pa.from_refs = std::move(f.from_refs);
  pa.to_refs = std::move(f.to_refs);
  pa.largest_product = std::move(f.largest_product);
  pa.entry_lower = f.entry_lower;
  pa.entry_upper = f.entry_upper;
  pa.reason = std::move(f.reason);
  pa.witness = std::move(f.witness);
  pa.explanation = std::move(f.explanation);
  if (f.split && f.split->split) {
    pa.reason += "; " + f.split->split_note;
    pa.inside_at_t_star = false;
  }
  return pa;
}

Finding empty_structural(const std::string& why) {
  Finding f{Consistency::NotConsistent, ProductShape::Empty, fmt::format("R^ij is empty (structural): {}", why)};
  f.explanation.set = DecidingSet::S_to;
  return f;
}

// Quick rejections from the outer rows of S_j alone (most pairs of a large library end here,
// before the per-sample table is built): a structural reason, or the equilibrium witness for
// the whole R_i × R_j.
std::optional<Finding> quick_rejection(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                                       const Box& Ri, const Box& Rj) {
  const auto pre = detail::outer_table(from, to);
  if (pre->structural_fail) return empty_structural(pre->structural_reason);
  if (pre->unsupported) return std::nullopt;
  const auto why = detail::equilibrium_witness_box(from, to, tube, *pre, Ri.lower(), Ri.upper(), Rj.lower(), Rj.upper());
  if (!why) return std::nullopt;
  Finding f{Consistency::NotConsistent, ProductShape::Empty,
            fmt::format("R^ij is empty: for every (r_{}, r_{}), {}", from.name, to.name, *why)};
  f.explanation = detail::explain_equilibrium(from, to, *pre, {Ri.lower(), Ri.upper(), Rj.lower(), Rj.upper()});
  return f;
}

// Every state of S_i(r_i) already lies in S_j(r_j) (and in X_i): entered at t* = 0.
std::optional<Finding> entered_at_start(const PairSearch& ps, const Box& Ri, const Box& Rj) {
  if (!detail::initial_inside(ps.from, ps.to, Ri.lower(), Ri.upper(), Rj.lower(), Rj.upper())) return std::nullopt;
  Finding f{Consistency::Consistent, ProductShape::Product,
            fmt::format("R^ij = R_{0} x R_{1}: S_{0}(r_{0}) lies inside S_{1}(r_{1}) and X_{0} for every pair, so "
                        "every state has entered at t* = 0",
                        ps.from.name, ps.to.name)};
  f.from_refs = ps.from.references;
  f.to_refs = ps.to.references;
  f.explanation = detail::explain_initial_inside({Ri.lower(), Ri.upper(), Rj.lower(), Rj.upper()});
  return f;
}

// Where the tube leaves X_i for the whole R_i (once per tube and `from`, XRows::whole): every
// box and point below lies in R_i, and their X_i checks start there. When the tube's segments
// cannot show it (a fixed S_i touching the boundary of a closed X_i: every outward-rounded
// enclosure pokes out), an invariant box in error coordinates may still prove X_i for all time
// and the whole R_i (box_invariance.hpp): then X_i holds on every segment.
void find_x_whole(const SetpointMode& from, const PairTable& T, const Box& Ri, const Box& Rj) {
  std::call_once(T.x->whole_once, [&] {
    const std::size_t all = T.samples == 0 ? 0 : T.samples - 1;
    {
      RoundUpward up;
      const RefBox whole = ref_box(Ri, Rj);
      const detail::BoxUpper bu(whole, T.in.ri_origin);
      detail::XProgress xp;
      xp.key(whole);
      xp.shown_to(T, bu, all);
      T.x->whole = xp.shown;
    }
    if (T.x->whole < all && detail::x_kept_by_invariant_box(from, Ri.lower(), Ri.upper())) T.x->whole = all;
  });
}

// The product [lo, hi], proven by the box scan bs.
Finding proven_product(const PairSearch& ps, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                       const detail::BoxScan& bs) {
  Finding f{Consistency::Consistent, ProductShape::Product};
  f.from_refs = Box(lo.head(ps.mi), hi.head(ps.mi));
  f.to_refs = Box(lo.tail(ps.mj), hi.tail(ps.mj));
  f.entry_upper = ps.T.times[bs.entry_sample];
  f.entry_lower = ps.T.times[bs.first_possible];
  {
    // (in the box scan's upward rounding: a product's margins are reported as that rounding
    // gives them)
    RoundUpward up;
    f.explanation = detail::explain_entered(ps.from, ps.to, ps.T, ref_range(lo, hi, ps.mi, ps.mj), bs.entry_sample);
  }
  f.split = &ps.T;
  return f;
}

// The whole product R_i × R_j in one box test.
std::optional<Finding> whole_product(PairSearch& ps) {
  detail::BoxScan bs;
  {
    RoundUpward up;
    bs = ps.scan(ps.full_lo, ps.full_hi);
  }
  if (!bs.entered) return std::nullopt;
  Finding f = proven_product(ps, ps.full_lo, ps.full_hi, bs);
  f.from_refs = ps.from.references;
  f.to_refs = ps.to.references;
  f.reason = fmt::format("R^ij = R_{0} x R_{1}: the whole product box lies in the polytope of t* = {2:.4g} s (exact box test)",
                         ps.from.name, ps.to.name, f.entry_upper);
  return f;
}

// Whether the tube shows X_i on all its segments for the whole R_i (XRows::whole): then no
// trajectory from S_i leaves X_i within the samples, and an exit witness search finds none.
bool x_shown_throughout(const PairTable& T) { return T.samples > 0 && T.x->whole + 1 >= T.samples; }

// No grid pair (nor the seed) was proven consistent: NotConsistent when one initial state leaves
// X_i before it can enter S_j (tried after the grid: a pair with a proven consistent point has
// no such witness, and the search costs as much as the grid), else Unknown with what limits the
// pairs closest to a decision (the centre of the capped box and the seed, the larger margin).
Finding no_consistent_pair(const PairSearch& ps, std::size_t total, const std::optional<Eigen::VectorXd>& seed) {
  const SetpointMode &from = ps.from, &to = ps.to;
  const auto ew = x_shown_throughout(ps.T)
                      ? std::nullopt
                      : detail::exit_witness_box(from, to, ps.tube, ps.T, ps.full_lo.head(ps.mi), ps.full_hi.head(ps.mi),
                                                 ps.full_lo.tail(ps.mj), ps.full_hi.tail(ps.mj), 0, detail::kExitScanSamples);
  if (ew) {
    Finding f{Consistency::NotConsistent, ProductShape::Empty,
              fmt::format("R^ij is empty: for every (r_{}, r_{}), {}", from.name, to.name, ew->reason)};
    f.witness = ew->x0;
    f.explanation = detail::explain_exit(from, ps.T, ref_range(ps.full_lo, ps.full_hi, ps.mi, ps.mj), ew->row, ew->time,
                                         ew->excess);
    return f;
  }
  Finding f{Consistency::Unknown, ProductShape::Empty,
            fmt::format("no reference pair of a {}-point grid over R_{} x R_{} was proven consistent", total, from.name,
                        to.name)};
  std::vector<Eigen::VectorXd> points{0.5 * (ps.glo + ps.ghi)};
  if (seed) points.push_back(*seed);
  for (const auto& q : points) {
    const Explanation e = detail::explain_undecided(from, to, ps.tube, ps.T,
                                                    detail::RefRange::point(q.head(ps.mi), q.tail(ps.mj)), ps.horizon);
    if (f.explanation.set == DecidingSet::None || (!std::isnan(e.margin) && !(e.margin <= f.explanation.margin)))
      f.explanation = e;
  }
  return f;
}

// Some pairs are consistent but their hull is not proven: NotProduct when (a, b), (c, d) are
// consistent and (a, d) provably is not, among the extreme points per coordinate and 24 random
// ones; else the shape stays Unknown.
Finding not_product_search(const PairSearch& ps, const std::vector<Eigen::VectorXd>& good, std::size_t total) {
  const Eigen::Index mi = ps.mi, mj = ps.mj;
  std::vector<std::size_t> cand;
  for (Eigen::Index l = 0; l < ps.dims; ++l) {
    std::size_t amin = 0, amax = 0;
    for (std::size_t q = 0; q < good.size(); ++q) {
      if (good[q](l) < good[amin](l)) amin = q;
      if (good[q](l) > good[amax](l)) amax = q;
    }
    cand.push_back(amin);
    cand.push_back(amax);
  }
  std::mt19937_64 rng(12345);
  for (int q = 0; q < 24; ++q) cand.push_back(std::uniform_int_distribution<std::size_t>(0, good.size() - 1)(rng));
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  // Every candidate r_i lies in the capped box inside R_i (as in no_consistent_pair).
  // The search asks decide for verdicts only: reasons and explanations cost a pass over the
  // whole table per undecided point, and only NotConsistent counts, which no pair whose
  // S_i(r_i) lies in S_j(r_j) and X_i can be (so the interval test of that is skipped too).
  // The pair that settles it is decided again with everything.
  detail::PointAsk ask;
  ask.exit_witness = !x_shown_throughout(ps.T);
  ask.reasons = false;
  ask.inside = false;
  // The reported pair is the first failing r_j of the last r_i candidate that has one: r_i runs
  // backwards and the search stops at the first with a failing r_j.
  std::optional<Finding> found;
  for (auto xi = cand.rbegin(); xi != cand.rend() && !found; ++xi)
    for (std::size_t y : cand) {
      const std::size_t x = *xi;
      if (x == y) continue;
      const Eigen::VectorXd a = good[x].head(mi), d = good[y].tail(mj);
      if (detail::decide(ps.from, ps.to, ps.tube, ps.T, a, d, ps.horizon, ask).verdict != Consistency::NotConsistent) continue;
      detail::PointAsk with_reasons = ask;
      with_reasons.reasons = true;
      with_reasons.inside.reset();
      const ConsistencyResult r = detail::decide(ps.from, ps.to, ps.tube, ps.T, a, d, ps.horizon, with_reasons);
      if (r.verdict != Consistency::NotConsistent) continue;
      found = Finding{Consistency::Consistent, ProductShape::NotProduct,
                      fmt::format("R^ij is not a product: ({0}, {1}) and ({2}, {3}) are proven consistent but ({0}, {3}) "
                                  "is not: {4}",
                                  vec_str(a), vec_str(good[x].tail(mj)), vec_str(good[y].head(mi)), vec_str(d), r.reason)};
      found->witness = r.witness;
      found->explanation = r.explanation;  // the pair (a, d) that fails, and why
      break;
    }
  if (found) return std::move(*found);
  Finding f{Consistency::Consistent, ProductShape::Unknown,
            fmt::format("{} of {} grid pairs are proven consistent, but neither a product box containing them nor a "
                        "NotProduct witness was found",
                        good.size(), total)};
  f.explanation.set = DecidingSet::R;
  return f;
}

// Beyond the paper: a product box inside R^ij, grown from the consistent grid pair closest to
// the centroid of the consistent pairs, added to f when proven.
void add_largest_product(PairSearch& ps, const std::vector<Eigen::VectorXd>& good, Finding& f) {
  const std::size_t best = detail::nearest_to_centroid(good);
  Eigen::VectorXd lo = good[best], hi = good[best];
  ps.proven_entry = 0;  // a new start: a point, not the boxes proven before
  detail::grow_box(ps, lo, hi);
  detail::BoxScan bs;
  {
    RoundUpward up;
    bs = ps.scan(lo, hi);
  }
  if (!bs.entered) return;
  const Eigen::Index mi = ps.mi, mj = ps.mj;
  f.largest_product = std::make_pair(Box(lo.head(mi), hi.head(mi)), Box(lo.tail(mj), hi.tail(mj)));
  f.entry_upper = ps.T.times[bs.entry_sample];
  f.entry_lower = ps.T.times[bs.first_possible];
  f.reason += fmt::format("; a product inside R^ij (beyond the paper): {} x {}", box_str(lo.head(mi), hi.head(mi)),
                          box_str(lo.tail(mj), hi.tail(mj)));
}

// Faces of a box that may fall short of the hull of the consistent grid pairs, relative to the
// hull's width, for the box still to stand for R^ij (product_inside).
constexpr double kHullSliver = 1e-3;

// The hull of the consistent grid pairs failed the box test: a proven box inside R^ij from the
// hull shrunk about a consistent pair and grown again (inner_box.hpp). A Product when S_j does
// not move with r_j (then R^ij = P × R_j is a product, whatever P's shape, and the box lies
// in it), or when each face of the box is within kHullSliver of the hull's width of the hull's
// face (or beyond it): the consistent set is then the hull up to slivers at its faces, where
// the entry time grows without bound or an edge state never enters, and the box stands for
// R^ij as a hull that is proven does.
// A moving target's hull is taken from a grid of at least kHullGrid points per axis (the
// pair's grid, or a finer one when the budget made it coarser): a hull of 3 points per axis
// says little of the consistent set's shape. Not when the coarse hull is already flat where
// the capped box is not (a consistent set thinner than the coarse step there): a heuristic of
// cost, never of soundness. At six reference coordinates the finer grid is 5^6 points per
// pair, and on synthetic libraries it ran for every such pair without finding a product.
constexpr int kHullGrid = 5;

std::optional<Finding> product_inside(PairSearch& ps, std::vector<Eigen::VectorXd> good, Eigen::VectorXd hlo,
                                      Eigen::VectorXd hhi, bool fixed, detail::GridSize grid) {
  const bool coarse_flat = ((hhi.array() <= hlo.array()) && (ps.ghi.array() > ps.glo.array())).any();
  if (!fixed && grid.per_axis < kHullGrid && !coarse_flat) {
    grid = detail::GridSize{kHullGrid, 1};
    for (Eigen::Index l = 0; l < ps.dims; ++l) grid.total *= static_cast<std::size_t>(kHullGrid);
    good = detail::consistent_grid_points(ps, grid);
    if (good.empty()) return std::nullopt;
    hlo = hhi = good[0];
    for (const auto& g : good) {
      hlo = hlo.cwiseMin(g);
      hhi = hhi.cwiseMax(g);
    }
  }
  // (a hull that is flat where the capped box is not: the consistent set is thinner than the
  // grid's step there, and the hull says nothing of its shape)
  if (!fixed && ((hhi.array() <= hlo.array()) && (ps.ghi.array() > ps.glo.array())).any()) return std::nullopt;
  Eigen::VectorXd lo, hi;
  if (!detail::shrunk_hull_box(ps, good, hlo, hhi, fixed, lo, hi)) return std::nullopt;
  const Eigen::ArrayXd sliver = kHullSliver * (hhi - hlo).array();
  if (!fixed && !((lo.array() <= hlo.array() + sliver).all() && (hi.array() >= hhi.array() - sliver).all()))
    return std::nullopt;
  std::size_t inside = 0;
  for (const auto& g : good) inside += (g.array() >= lo.array()).all() && (g.array() <= hi.array()).all() ? 1 : 0;
  detail::BoxScan bs;
  {
    RoundUpward up;
    bs = ps.scan(lo, hi);
  }
  Finding f = proven_product(ps, lo, hi, bs);
  f.reason = fmt::format(
      "R^ij contains {} x {}, proven consistent (exact box test at t* = {:.4g} s), which holds {} of the {} consistent "
      "pairs of a {}-point grid: {}; the hull of those pairs is not proven, the box is that hull shrunk about a "
      "consistent pair until proven, then grown (its faces the largest found)",
      box_str(lo.head(ps.mi), hi.head(ps.mi)), box_str(lo.tail(ps.mj), hi.tail(ps.mj)), f.entry_upper, inside,
      good.size(), grid.total,
      fixed ? fmt::format("R^ij is a product, R^ij = P x R_{0}, since S_{0} does not move with r_{0}", ps.to.name)
            : fmt::format("its faces are within {} of the hull's width of the hull's", kHullSliver));
  return f;
}

// Steps 2-5 once the table is built and neither t* = 0 nor the whole product decided: the grid
// and the seed, then the hull of the consistent pairs grown face by face, else NotProduct.
Finding search_rij(PairSearch& ps, const PairOptions& options) {
  detail::GridSize grid = detail::grid_size(ps, options);
  // Grid points and the seed all lie in the capped box: skip both when no point of it can be
  // consistent (the Unknown pairs otherwise pay the whole grid for nothing).
  const bool may_enter = !detail::fast_paths().box_prefilter ||
                         detail::box_may_enter(ps.T, ps.box(ps.glo, ps.ghi), ps.horizon);
  std::vector<Eigen::VectorXd> good;
  std::optional<Eigen::VectorXd> seed;
  if (may_enter) {
    good = detail::consistent_grid_points(ps, grid);
    seed = detail::equilibrium_seed(ps);
    if (seed) {
      RoundUpward up;
      if (detail::scan_point(ps.T, seed->data(), seed->data() + ps.mi, ps.horizon).entered) good.push_back(*seed);
    }
  }
  if (good.empty() && may_enter && ps.mi > 0 && ps.mj > 0 && detail::target_fixed(ps.to)) {
    // The budget spread over r_j too left few points per r_i axis: a grid over r_i alone.
    detail::GridSize finer;
    good = detail::ri_grid_points(ps, options, finer);
    if (!good.empty()) grid = finer;
  }
  if (good.empty()) return no_consistent_pair(ps, grid.total, seed);
  Eigen::VectorXd hlo = good[0], hhi = good[0];
  for (const auto& g : good) {
    hlo = hlo.cwiseMin(g);
    hhi = hhi.cwiseMax(g);
  }
  if (detail::box_proven(ps, hlo, hhi)) {
    detail::grow_box(ps, hlo, hhi);
    detail::BoxScan bs;
    {
      RoundUpward up;
      bs = ps.scan(hlo, hhi);  // (the last box proven: its entry is proven_entry)
    }
    Finding f = proven_product(ps, hlo, hhi, bs);
    f.reason = fmt::format(
        "R^ij = {} x {} (up to the approximation): this product is proven consistent (exact box test at t* = {:.4g} "
        "s), contains every consistent pair of a {}-point grid, and {}",
        box_str(hlo.head(ps.mi), hhi.head(ps.mi)), box_str(hlo.tail(ps.mj), hhi.tail(ps.mj)), f.entry_upper, grid.total,
        detail::describe_faces(detail::face_witnesses(ps, hlo, hhi)));
    return f;
  }
  const bool fixed = detail::target_fixed(ps.to);
  if (fixed) {
    // R^ij = P × R_j: no NotProduct witness exists, a proven box inside is the answer.
    if (auto p = product_inside(ps, good, hlo, hhi, true, grid)) return std::move(*p);
  }
  Finding f = not_product_search(ps, good, grid.total);
  if (!fixed && f.shape != ProductShape::NotProduct) {
    if (auto p = product_inside(ps, good, hlo, hhi, false, grid)) return std::move(*p);
  }
  if (options.largest_product_when_not_product) add_largest_product(ps, good, f);
  return f;
}

// Removes the pair's table from the tube's cache when the caller does not keep it.
struct DropTable {
  const SetpointMode& from;
  const SetpointMode& to;
  const ModeTube& tube;
  bool active;
  ~DropTable() {
    if (active) detail::drop_pair_table(from, to, tube);
  }
};

}  // namespace

BoxCheck check_product_box(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube, const Box& from_box,
                           const Box& to_box, double horizon) {
  detail::check_pair_inputs(from, to, tube, "check_product_box");
  if (from_box.dim() != from.reference_dim() || to_box.dim() != to.reference_dim())
    throw std::invalid_argument("check_product_box: box dimensions must match the reference dimensions");
  const auto table = detail::pair_table(from, to, tube);
  BoxCheck bc;
  if (table->structural_fail || table->unsupported) return bc;
  RoundUpward up;
  const detail::BoxScan bs = detail::scan_box(*table, ref_box(from_box, to_box), horizon);
  if (bs.entered) {
    bc.consistent = true;
    bc.entry_upper = table->times[bs.entry_sample];
    bc.entry_lower = table->times[bs.first_possible];
  }
  return bc;
}

PairAnalysis analyse_pair(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                          const PairOptions& options) {
  detail::check_pair_inputs(from, to, tube, "analyse_pair");
  if (options.grid_points < 2) throw std::invalid_argument("analyse_pair: grid_points must be >= 2");
  if (!(options.unbounded_cap > 0)) throw std::invalid_argument("analyse_pair: unbounded_cap must be > 0");
  const Box Ri = closed_inside(from.references), Rj = closed_inside(to.references);
  if (auto f = quick_rejection(from, to, tube, Ri, Rj)) return result(std::move(*f));
  const auto table = detail::pair_table(from, to, tube);
  const PairTable& T = *table;
  const DropTable drop{from, to, tube, !options.keep_table};
  if (T.structural_fail) return result(empty_structural(T.structural_reason));
  if (T.unsupported) return result(Finding{Consistency::Unknown, ProductShape::Unknown, T.unsupported_reason});
  const Eigen::Index mi = from.reference_dim(), mj = to.reference_dim();
  PairSearch ps{from, to, tube, T, options.horizon, mi, mj, mi + mj, {}, {}, {}, {}, options.unbounded_cap, {}, 0};
  ps.full_lo.resize(ps.dims);
  ps.full_hi.resize(ps.dims);
  ps.full_lo << Ri.lower(), Rj.lower();
  ps.full_hi << Ri.upper(), Rj.upper();
  ps.glo = ps.full_lo.cwiseMax(-options.unbounded_cap);
  ps.ghi = ps.full_hi.cwiseMin(options.unbounded_cap);
  ps.glo = ps.glo.cwiseMin(ps.ghi);
  if (auto f = entered_at_start(ps, Ri, Rj)) return result(std::move(*f));
  find_x_whole(from, T, Ri, Rj);
  ps.x_progress.floor = T.x->whole;
  if (auto f = whole_product(ps)) return result(std::move(*f));
  return result(search_rij(ps, options));
}

}  // namespace switchyard::reach
