// analyse_pair: R^ij over R_i × R_j and the product decision. docs/reach.md, "R^ij".
#include <switchyard/reach/pair_analysis.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <variant>

#include <fmt/format.h>

#include "consistency_detail.hpp"
#include "explain_detail.hpp"
#include "fast_paths.hpp"
#include "internal.hpp"
#include "pair_table.hpp"
#include "row_order.hpp"

namespace switchyard::reach {
namespace {

using detail::kInf;
using detail::LinearRows;
using detail::PairTable;
using detail::SampledRows;

// Faces are pushed to a relative kFaceTolerance of the farthest position proven.
constexpr double kFaceTolerance = 1e-9;

// Upper bound of max over [lo, hi] of c·x + d·|x − o| (d >= 0, o finite), inside RoundUpward.
double term_max(double c, double d, double lo, double hi, double o = 0.0) {
  auto at = [&](double x) -> double {
    if (std::isinf(x)) {
      const double coef = (x > 0 ? c : -c) + d;
      if (coef > 0) return kInf;
      if (coef < 0) return -kInf;
      return 0.0;
    }
    return c * x + d * std::max(x - o, o - x);
  };
  return std::max(at(lo), at(hi));
}

struct RefBox {
  Eigen::VectorXd lo_i, hi_i, lo_j, hi_j;
};

// Whether a row holds on a whole box: upper(Σ_l term_max(...)) against the row's rhs. The box's
// ends and their distances |x − o| are computed once (upward, as term_max computes them), so
// each row is the same sums, bit for bit, without recomputing them; unbounded ends take
// term_max itself. The rows of one table share ri_origin (build finishes
// in, x and out with the tube's reference origin).
class BoxTerms {
 public:
  BoxTerms(const RefBox& b, const Eigen::VectorXd& origin) : mi_(b.lo_i.size()), mj_(b.lo_j.size()) {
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
  bool holds(const LinearRows& L, Eigen::Index row) const {
    const double* c = L.coef.data() + row * L.coef.cols();
    double s = 0.0;
    for (Eigen::Index l = 0; l < mi_; ++l) s += term(c[l], c[mi_ + l], l);
    for (Eigen::Index l = 0; l < mj_; ++l) s += term(c[2 * mi_ + l], c[2 * mi_ + mj_ + l], mi_ + l);
    if (std::isnan(s)) return false;
    const double r = L.rhs(row);
    return L.strict[static_cast<std::size_t>(row)] ? s < r : s <= r;
  }
  /// Σ of row q's target terms (over r_j) but coordinate `skip` of (r_i, r_j) (constant over
  /// the samples).
  double target_part(const SampledRows& R, Eigen::Index q, Eigen::Index skip = -1) const {
    const double* c = R.target_row(q);
    double v = 0.0;
    for (Eigen::Index l = 0; l < mj_; ++l)
      if (mi_ + l != skip) v += term(c[l], c[mj_ + l], mi_ + l);
    return v;
  }
  /// Σ of row q's tube terms at sample s (over r_i) but coordinate `skip`, and its constant.
  double tube_part(const SampledRows& R, std::size_t s, Eigen::Index q, Eigen::Index skip = -1) const {
    const double* c = R.tube(s, q);
    double v = 0.0;
    for (Eigen::Index l = 0; l < mi_; ++l)
      if (l != skip) v += term(c[l], c[mi_ + l], l);
    return v + c[2 * mi_];
  }
  /// Row q at sample s, given its target_part.
  bool holds(const SampledRows& R, std::size_t s, Eigen::Index q, double target) const {
    const double v = tube_part(R, s, q) + target;
    if (std::isnan(v)) return false;
    const double b = R.b(q);
    return R.strict[static_cast<std::size_t>(q)] ? v < b : v <= b;
  }
  /// Σ of the row's terms over every coordinate of (r_i, r_j) but `skip`, in the same order.
  double sum_except(const LinearRows& L, Eigen::Index row, Eigen::Index skip) const {
    const double* c = L.coef.data() + row * L.coef.cols();
    double s = 0.0;
    for (Eigen::Index l = 0; l < mi_; ++l)
      if (l != skip) s += term(c[l], c[mi_ + l], l);
    for (Eigen::Index l = 0; l < mj_; ++l)
      if (mi_ + l != skip) s += term(c[2 * mi_ + l], c[2 * mi_ + mj_ + l], mi_ + l);
    return s;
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

// Whether an entry row provably fails for the box (somewhere in it: its maximum over the box
// exceeds b, so the box test cannot pass) at every sample of a block of samples
// (DirectionRows::blocks): a lower bound, rounded down, of the exact value whose upper bound
// BoxTerms::holds computes. At an end x of a box side, α_s x ≥ min(min α x, max α x) and
// d_s |x − r0| ≥ min d |x − r0| (d ≥ 0) at every sample of the block, and the row's value over
// the box is at least its value at either end. A scan passes such blocks: the same answers.
// (box_may_enter asks the stronger question, fails_everywhere: at every point of the box.)
class BlockTest {
 public:
  // Inside RoundUpward (fail_above_ is rounded up).
  BlockTest(const PairTable& t, const RefBox& b) : t_(t), b_(b) {
    const Eigen::Index mi = t.mi, mj = t.mj, n = t.n_in;
    usable_ = b.lo_i.allFinite() && b.hi_i.allFinite() && b.lo_j.allFinite() && b.hi_j.allFinite();
    if (!usable_) return;
    lo_abs_.resize(static_cast<std::size_t>(mi));
    hi_abs_.resize(static_cast<std::size_t>(mi));
    fail_above_.resize(static_cast<std::size_t>(n));
    {
      RoundDownward down;
      for (Eigen::Index l = 0; l < mi; ++l) {
        const double o = t.in.ri_origin(l);
        lo_abs_[static_cast<std::size_t>(l)] = std::max(b.lo_i(l) - o, o - b.lo_i(l));
        hi_abs_[static_cast<std::size_t>(l)] = std::max(b.hi_i(l) - o, o - b.hi_i(l));
      }
      for (Eigen::Index q = 0; q < n; ++q) {
        const double* c = t.in.target_row(q);
        double v = 0.0;
        for (Eigen::Index l = 0; l < mj; ++l)
          v += std::max(c[l] * b.lo_j(l) + c[mj + l] * std::abs(b.lo_j(l)), c[l] * b.hi_j(l) + c[mj + l] * std::abs(b.hi_j(l)));
        fail_above_[static_cast<std::size_t>(q)] = v;
      }
    }
    for (Eigen::Index q = 0; q < n; ++q)
      fail_above_[static_cast<std::size_t>(q)] = t.in.b(q) - fail_above_[static_cast<std::size_t>(q)];
  }
  bool usable() const { return usable_; }
  bool fails_somewhere(std::size_t k, Eigen::Index q) const {
    const Eigen::Index mi = t_.mi;
    const double* B = t_.in.dirs[static_cast<std::size_t>(q)]->block(k);
    RoundDownward down;
    double v = 0.0;
    for (Eigen::Index l = 0; l < mi; ++l) {
      const double lo = b_.lo_i(l), hi = b_.hi_i(l), d = B[2 * mi + l];
      v += std::max(std::min(B[l] * lo, B[mi + l] * lo) + d * lo_abs_[static_cast<std::size_t>(l)],
                    std::min(B[l] * hi, B[mi + l] * hi) + d * hi_abs_[static_cast<std::size_t>(l)]);
    }
    v += B[3 * mi];
    return v > fail_above_[static_cast<std::size_t>(q)];  // (NaN: not shown)
  }

 private:
  const PairTable& t_;
  const RefBox& b_;
  bool usable_ = false;
  std::vector<double> lo_abs_, hi_abs_, fail_above_;
};

struct BoxScan {
  bool entered = false;
  std::size_t entry_sample = 0;
  std::size_t first_possible = 0;
};

// What scan_box found out about the X_i rows for one r_i box. Those rows have zero r_j
// coefficients (term_max of 0, 0 is 0 on any interval), so their verdicts depend on the r_i box
// alone: growing an r_j face, or scanning the same r_i box again, starts where the last scan
// stopped.
struct XProgress {
  Eigen::VectorXd lo_i, hi_i;  // the r_i box (size 0: nothing known yet)
  std::size_t shown = 0;       // segments [0, shown) shown inside X_i
  bool failed = false;         // and segment `shown` could not be shown
  /// Known for every r_i box this is keyed to (XRows::whole, when the boxes lie inside the
  /// reference box): segments [0, floor) are shown.
  std::size_t floor = 0;
  /// Keys this to the r_i box of b (forgetting what was known of another box).
  void key(const RefBox& b) {
    if (lo_i.size() == b.lo_i.size() && lo_i == b.lo_i && hi_i == b.hi_i) return;
    *this = XProgress{b.lo_i, b.hi_i, floor, false, floor};
  }
  /// Whether X_i is shown on segments [0, need) for the box of bt (computed inside
  /// RoundUpward, keyed to this), resuming where the last call stopped.
  bool shown_to(const PairTable& t, const BoxTerms& bt, std::size_t need) {
    while (shown < need) {
      if (failed) return false;
      for (Eigen::Index q = 0; q < t.n_x; ++q)
        if (!bt.holds(t.x->rows, static_cast<Eigen::Index>(shown) * t.n_x + q)) {
          failed = true;
          return false;
        }
      ++shown;
    }
    return true;
  }
};

// Like scan_point, for a whole box (inside RoundUpward). The entry is searched from sample
// `start` on (X_i is still shown from t = 0): a caller that knows that no earlier sample can
// be the box's entry (the entry of a smaller box it contains, see grow) saves the scan; an
// entry found is proven all the same.
BoxScan scan_box(const PairTable& t, const RefBox& b, double horizon, XProgress* xp = nullptr, std::size_t start = 0) {
  BoxScan bs;
  const std::size_t K = t.samples;
  const BoxTerms bt(b, t.in.ri_origin);
  XProgress local;
  XProgress& x = xp ? *xp : local;
  x.key(b);
  Eigen::Index first_in = 0;
  std::vector<double> in_target(static_cast<std::size_t>(t.n_in));
  for (Eigen::Index q = 0; q < t.n_in; ++q) in_target[static_cast<std::size_t>(q)] = bt.target_part(t.in, q);
  const BlockTest blocks(t, b);
  constexpr std::size_t kB = detail::DirectionRows::kBlock;
  const bool skip_blocks = detail::fast_paths().block_skipping;
  for (std::size_t s = start; s < K; ++s) {
    if (t.times[s] > horizon) break;
    const std::size_t need = std::max<std::size_t>(s, 1);
    if (need > K - 1) break;
    if ((s % kB == 0 || s == start) && t.n_in > 0 && blocks.usable() && skip_blocks) {
      const std::size_t k = s / kB;
      if (detail::some_row(t.n_in, first_in, [&](Eigen::Index q) { return blocks.fails_somewhere(k, q); })) {
        // No entry in this block; the X_i rows of its segments are checked at the next sample
        // examined (shown_to resumes where it stopped).
        s = std::min(K, (k + 1) * kB) - 1;
        continue;
      }
    }
    if (!x.shown_to(t, bt, need)) break;
    if (!t.time_ok[s]) continue;
    auto in_holds = [&](Eigen::Index q) { return bt.holds(t.in, s, q, in_target[static_cast<std::size_t>(q)]); };
    if (detail::all_rows_hold(t.n_in, first_in, in_holds)) {
      bs.entered = true;
      bs.entry_sample = s;
      break;
    }
  }
  if (bs.entered) {
    bs.first_possible = bs.entry_sample;
    std::vector<double> out_target(static_cast<std::size_t>(t.n_out));
    for (Eigen::Index q = 0; q < t.n_out; ++q) out_target[static_cast<std::size_t>(q)] = bt.target_part(t.out, q);
    for (std::size_t seg = 0; seg < bs.entry_sample; ++seg) {
      bool disjoint = false;
      for (Eigen::Index q = 0; q < t.n_out && !disjoint; ++q)
        disjoint = bt.holds(t.out, seg, q, out_target[static_cast<std::size_t>(q)]);
      if (!disjoint) {
        bs.first_possible = seg;
        break;
      }
    }
    if (t.split) bs.first_possible = 0;  // the states already in S_j entered at t = 0
  }
  return bs;
}

// The largest v ≥ cur with cur ≤ v such that  c v + d |v − o| ≤ R, given that it holds at cur
// (−inf when it does not hold at cur, +inf when it holds for every larger v). Round to nearest:
// a proposal, verified by scan_box.
double row_threshold_up(double c, double d, double o, double cur, double R) {
  auto at = [&](double x) { return c * x + d * std::abs(x - o); };
  if (std::isnan(R) || !(at(cur) <= R)) return -kInf;
  if (c + d <= 0.0) return kInf;
  const double v1 = (R + d * o) / (c + d);
  if (v1 >= o) return v1;
  return (c - d > 0.0) ? (R - d * o) / (c - d) : cur;
}

// For one face of the box b (coordinate l of (r_i, r_j), upper side or lower), the position to
// which it can move outward with the box still inside some time's polytope: the max over
// samples s of the min of the thresholds of s's entry rows and of the X_i rows of the segments
// before s, each row being monotone in the face position (term_max of a convex term). Lower
// faces are handled mirrored (x = −v), so "outward" is always "up". Round to nearest: a
// proposal for grow, which verifies it with scan_box.
// `start`: samples before it cannot be the entry of b (b's proven entry sample, see scan_box),
// so their entry rows, which do not hold at b, give no threshold. xp: what is known of X_i for
// b's r_i box (extended here for r_j faces: the X_i rows do not involve r_j, so for those
// faces they only cut the scan where X_i is no longer shown).
double face_limit(const PairTable& t, const RefBox& b, Eigen::Index l, bool upper, double horizon, std::size_t start,
                  XProgress& xp) {
  const Eigen::Index mi = t.mi, mj = t.mj;
  const bool on_i = l < mi;
  const Eigen::Index ci = on_i ? l : l - mi;
  const Eigen::VectorXd& lo = on_i ? b.lo_i : b.lo_j;
  const Eigen::VectorXd& hi = on_i ? b.hi_i : b.hi_j;
  const double cur = upper ? hi(ci) : lo(ci);
  const double fixed = upper ? lo(ci) : hi(ci);
  const BoxTerms bt(b, t.in.ri_origin);  // (round to nearest, as this proposal is computed)
  auto threshold = [&](const LinearRows& L, Eigen::Index row) {
    const double* c = L.coef.data() + row * L.coef.cols();
    const double rest = bt.sum_except(L, row, l);
    const double cl = on_i ? c[ci] : c[2 * mi + ci];
    const double dl = on_i ? c[mi + ci] : c[2 * mi + mj + ci];
    const double ol = on_i ? L.ri_origin(ci) : 0.0;
    const double R = L.rhs(row) - rest;
    // term_max takes the larger of the two ends: the fixed side must hold as well.
    if (!(term_max(cl, dl, fixed, fixed, ol) <= R)) return -kInf;
    return upper ? row_threshold_up(cl, dl, ol, cur, R) : row_threshold_up(-cl, dl, -ol, -cur, R);
  };
  // The same for entry row q at sample s; its target terms but l's are the same at every sample.
  std::vector<double> target_rest(static_cast<std::size_t>(t.n_in));
  for (Eigen::Index q = 0; q < t.n_in; ++q) target_rest[static_cast<std::size_t>(q)] = bt.target_part(t.in, q, l);
  auto in_threshold = [&](std::size_t s, Eigen::Index q) {
    const SampledRows& R = t.in;
    const double* c = on_i ? R.tube(s, q) : R.target_row(q);
    const double rest = bt.tube_part(R, s, q, on_i ? ci : -1) + target_rest[static_cast<std::size_t>(q)];
    const double cl = c[ci];
    const double dl = on_i ? c[mi + ci] : c[mj + ci];
    const double ol = on_i ? R.ri_origin(ci) : 0.0;
    const double Rv = R.b(q) - rest;
    if (!(term_max(cl, dl, fixed, fixed, ol) <= Rv)) return -kInf;
    return upper ? row_threshold_up(cl, dl, ol, cur, Rv) : row_threshold_up(-cl, dl, -ol, -cur, Rv);
  };
  // An upper bound of row q's thresholds over a block k of samples (DirectionRows::blocks),
  // in the outward coordinate u (u = v upper, −v lower): with c ≥ c_min, d ≥ d_min and the
  // other terms ≥ rest_min there, the row's value at u ≥ u0 = max(cur, o, 0) is at least
  // (c_min + d_min) u − d_min o + rest_min, which passes b beyond u* = (b − rest_min + d_min o)
  // / (c_min + d_min) (when c_min + d_min > 0); so no threshold of the block exceeds
  // max(u0, u*). Only to pass blocks that cannot beat `best` (with a margin far above rounding:
  // the proposal is the same).
  const bool finite_box = b.lo_i.allFinite() && b.hi_i.allFinite() && b.lo_j.allFinite() && b.hi_j.allFinite();
  auto block_cap = [&](std::size_t k, Eigen::Index q) -> double {
    const double* B = t.in.dirs[static_cast<std::size_t>(q)]->block(k);
    double rest = target_rest[static_cast<std::size_t>(q)] + B[3 * mi];
    for (Eigen::Index m = 0; m < mi; ++m) {
      if (on_i && m == ci) continue;
      const double lo_m = b.lo_i(m), hi_m = b.hi_i(m), o = t.in.ri_origin(m), d = B[2 * mi + m];
      rest += std::max(std::min(B[m] * lo_m, B[mi + m] * lo_m) + d * std::abs(lo_m - o),
                       std::min(B[m] * hi_m, B[mi + m] * hi_m) + d * std::abs(hi_m - o));
    }
    double cmin, cmax, dmin, o;
    if (on_i) {
      cmin = B[ci];
      cmax = B[mi + ci];
      dmin = B[2 * mi + ci];
      o = t.in.ri_origin(ci);
    } else {
      const double* c = t.in.target_row(q);
      cmin = cmax = c[ci];
      dmin = c[mj + ci];
      o = 0.0;
    }
    if (!upper) {
      const double c0 = cmin;
      cmin = -cmax;
      cmax = -c0;
      o = -o;
    }
    const double slope = cmin + dmin;
    if (!(slope > 0.0)) return kInf;
    const double u0 = std::max({upper ? cur : -cur, o, 0.0});
    const double ustar = (t.in.b(q) - rest + dmin * o) / slope;
    if (std::isnan(ustar)) return kInf;
    return std::max(u0, ustar);
  };
  auto block_passes = [&](std::size_t k, double best_now, Eigen::Index& first) {
    if (!finite_box || t.n_in == 0 || !std::isfinite(best_now)) return false;
    const double below = best_now - 1e-9 * std::max(1.0, std::abs(best_now));
    if (block_cap(k, first) < below) return true;
    for (Eigen::Index q = 0; q < t.n_in; ++q)
      if (q != first && block_cap(k, q) < below) {
        first = q;
        return true;
      }
    return false;
  };
  const std::size_t K = t.samples;
  double best = -kInf;      // outward coordinates
  double x_prefix = kInf;   // min threshold over the X_i rows of segments [0, checked_x)
  // X_i rows on segments before XRows::whole hold on the whole R_i (xp.floor): their thresholds
  // lie beyond R_i's face, where the face stops anyway.
  std::size_t checked_x = on_i ? std::min(xp.floor, K == 0 ? 0 : K - 1) : 0;
  Eigen::Index first_in = 0, first_block = 0;
  std::size_t passed_to = 0;  // samples before it lie in a block that cannot beat best
  constexpr std::size_t kB = detail::DirectionRows::kBlock;
  std::optional<BoxTerms> bt_up;  // for r_j faces: X_i shown as scan_box shows it
  if (!on_i) {
    RoundUpward up;
    bt_up.emplace(b, t.in.ri_origin);
    xp.key(b);
  }
  for (std::size_t s = 0; s < K; ++s) {
    if (t.times[s] > horizon) break;
    const std::size_t need = std::max<std::size_t>(s, 1);
    if (need > K - 1) break;
    if (on_i) {
      while (checked_x < need) {
        for (Eigen::Index q = 0; q < t.n_x; ++q)
          x_prefix = std::min(x_prefix, threshold(t.x->rows, static_cast<Eigen::Index>(checked_x) * t.n_x + q));
        ++checked_x;
      }
    } else if (s >= start) {
      RoundUpward up;
      if (!xp.shown_to(t, *bt_up, need)) x_prefix = -kInf;
    }
    if (x_prefix <= best) break;  // x_prefix only decreases: no later sample does better
    if (s < start || !t.time_ok[s]) continue;
    if (s >= passed_to && (s % kB == 0 || s == start) && block_passes(s / kB, best, first_block))
      passed_to = (s / kB + 1) * kB;
    if (s < passed_to) continue;
    // A sample whose entry rows cannot beat `best` changes nothing, whichever row shows it: the
    // row that showed it at the last sample is tried first (it usually does again).
    double e = t.n_in ? in_threshold(s, first_in) : kInf;
    for (Eigen::Index q = 0; q < t.n_in && e > best; ++q)
      if (q != first_in) {
        e = std::min(e, in_threshold(s, q));
        if (e <= best) first_in = q;
      }
    best = std::max(best, std::min(e, x_prefix));
  }
  return upper ? best : -best;
}

// Lower bound of min over [lo, hi] (finite) of c·x + d·|x − o| (d >= 0): the convex term is
// smallest at an end or at the kink. Inside RoundDownward.
double term_min(double c, double d, double lo, double hi, double o) {
  auto at = [&](double x) { return c * x + d * std::max(x - o, o - x); };
  return std::min({at(lo), at(hi), at(std::clamp(o, lo, hi))});
}

// Whether some point of the (finite) box b, inside R_i, might be consistent: a necessary condition, each
// row on its own. False when, at every sample, some entry row fails at every point of the box,
// or an X_i row fails everywhere on an earlier segment (row lower bounds in downward
// rounding, so "fails everywhere" is proven). Then no point test in the box can succeed.
bool box_may_enter(const PairTable& t, const RefBox& b, double horizon) {
  RoundDownward down;
  auto row_may_hold = [&](const LinearRows& L, Eigen::Index row) {
    const double* c = L.coef.data() + row * L.coef.cols();
    const Eigen::Index mi = L.mi, mj = L.mj;
    double s = 0.0;
    for (Eigen::Index l = 0; l < mi; ++l) s += term_min(c[l], c[mi + l], b.lo_i(l), b.hi_i(l), L.ri_origin(l));
    for (Eigen::Index l = 0; l < mj; ++l) s += term_min(c[2 * mi + l], c[2 * mi + mj + l], b.lo_j(l), b.hi_j(l), 0.0);
    return !(s > L.rhs(row));  // NaN: may hold
  };
  // Entry rows: the tube terms at the sample, and the target terms (the same at every sample).
  std::vector<double> target_min(static_cast<std::size_t>(t.n_in));
  for (Eigen::Index q = 0; q < t.n_in; ++q) {
    const double* c = t.in.target_row(q);
    double v = 0.0;
    for (Eigen::Index l = 0; l < t.mj; ++l) v += term_min(c[l], c[t.mj + l], b.lo_j(l), b.hi_j(l), 0.0);
    target_min[static_cast<std::size_t>(q)] = v;
  }
  auto in_may_hold = [&](std::size_t s, Eigen::Index q) {
    const double* c = t.in.tube(s, q);
    const Eigen::Index mi = t.mi;
    double v = 0.0;
    for (Eigen::Index l = 0; l < mi; ++l) v += term_min(c[l], c[mi + l], b.lo_i(l), b.hi_i(l), t.in.ri_origin(l));
    v += c[2 * mi];
    v += target_min[static_cast<std::size_t>(q)];
    return !(v > t.in.b(q));  // NaN: may hold
  };
  // Row q fails at every point of the box and every sample of block k when a lower bound of its
  // value over both exceeds b: per coordinate, c x + d |x − o| ≥ min(min α x, max α x) +
  // min d |x − o| there, a piecewise linear function smallest at an end of the side or at a
  // breakpoint (0, o) inside it. Such blocks are passed (no point test could enter there).
  const bool finite_box = b.lo_i.allFinite() && b.hi_i.allFinite() && detail::fast_paths().block_skipping;
  auto fails_everywhere = [&](std::size_t k, Eigen::Index q) {
    const double* B = t.in.dirs[static_cast<std::size_t>(q)]->block(k);
    const Eigen::Index mi = t.mi;
    double v = 0.0;
    for (Eigen::Index l = 0; l < mi; ++l) {
      const double lo = b.lo_i(l), hi = b.hi_i(l), o = t.in.ri_origin(l);
      auto h = [&](double x) { return std::min(B[l] * x, B[mi + l] * x) + B[2 * mi + l] * std::max(x - o, o - x); };
      v += std::min({h(lo), h(hi), h(std::clamp(o, lo, hi)), h(std::clamp(0.0, lo, hi))});
    }
    v += B[3 * mi];
    v += target_min[static_cast<std::size_t>(q)];
    return v > t.in.b(q);  // (NaN: not shown)
  };
  constexpr std::size_t kB = detail::DirectionRows::kBlock;
  Eigen::Index first_in = 0;
  const std::size_t K = t.samples;
  // (X_i holds on the whole R_i, and so on this box, before XRows::whole)
  std::size_t checked_x = std::min(t.x->whole, K == 0 ? 0 : K - 1);
  for (std::size_t s = 0; s < K; ++s) {
    if (t.times[s] > horizon) return false;
    const std::size_t need = std::max<std::size_t>(s, 1);
    if (need > K - 1) return false;
    if (s % kB == 0 && t.n_in > 0 && finite_box) {
      if (detail::some_row(t.n_in, first_in, [&](Eigen::Index q) { return fails_everywhere(s / kB, q); })) {
        s = std::min(K, (s / kB + 1) * kB) - 1;  // (the X_i rows of its segments: at the next sample)
        continue;
      }
    }
    for (; checked_x < need; ++checked_x)
      for (Eigen::Index q = 0; q < t.n_x; ++q)
        if (!row_may_hold(t.x->rows, static_cast<Eigen::Index>(checked_x) * t.n_x + q)) return false;
    if (!t.time_ok[s]) continue;
    bool all = true;
    for (Eigen::Index q = 0; q < t.n_in && all; ++q) all = in_may_hold(s, q);
    if (all) return true;
  }
  return false;
}

RefBox ref_box(const Box& bi, const Box& bj) { return {bi.lower(), bi.upper(), bj.lower(), bj.upper()}; }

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
  const BoxScan bs = scan_box(*table, ref_box(from_box, to_box), horizon);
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
  PairAnalysis pa;
  const Box Ri = closed_inside(from.references), Rj = closed_inside(to.references);
  const detail::RefRange whole_range{Ri.lower(), Ri.upper(), Rj.lower(), Rj.upper()};
  // Quick rejections first, from the outer rows of S_j alone (most pairs of a large library
  // end here, before the per-sample table is built).
  {
    const auto pre = detail::outer_table(from, to);
    if (pre->structural_fail) {
      pa.verdict = Consistency::NotConsistent;
      pa.shape = ProductShape::Empty;
      pa.reason = fmt::format("R^ij is empty (structural): {}", pre->structural_reason);
      pa.explanation.set = DecidingSet::S_to;
      return pa;
    }
    if (!pre->unsupported)
      if (auto why = detail::equilibrium_witness_box(from, to, tube, *pre, Ri.lower(), Ri.upper(), Rj.lower(), Rj.upper())) {
        pa.verdict = Consistency::NotConsistent;
        pa.shape = ProductShape::Empty;
        pa.reason = fmt::format("R^ij is empty: for every (r_{}, r_{}), {}", from.name, to.name, *why);
        pa.explanation = detail::explain_equilibrium(from, to, *pre, whole_range);
        return pa;
      }
  }
  const auto table_ptr = detail::pair_table(from, to, tube);
  const PairTable& T = *table_ptr;
  struct Drop {
    const SetpointMode& from;
    const SetpointMode& to;
    const ModeTube& tube;
    bool active;
    ~Drop() {
      if (active) detail::drop_pair_table(from, to, tube);
    }
  } drop{from, to, tube, !options.keep_table};
  if (T.structural_fail) {
    pa.verdict = Consistency::NotConsistent;
    pa.shape = ProductShape::Empty;
    pa.reason = fmt::format("R^ij is empty (structural): {}", T.structural_reason);
    pa.explanation.set = DecidingSet::S_to;
    return pa;
  }
  if (T.unsupported) {
    pa.reason = T.unsupported_reason;
    return pa;
  }
  const Eigen::Index mi = from.reference_dim(), mj = to.reference_dim();
  const double horizon = options.horizon;
  // 0. Every state of S_i(r_i) already lies in S_j(r_j) (and in X_i): entered at t* = 0.
  if (detail::initial_inside(from, to, Ri.lower(), Ri.upper(), Rj.lower(), Rj.upper())) {
    pa.verdict = Consistency::Consistent;
    pa.shape = ProductShape::Product;
    pa.from_refs = from.references;
    pa.to_refs = to.references;
    pa.entry_lower = pa.entry_upper = 0.0;
    pa.reason = fmt::format("R^ij = R_{0} x R_{1}: S_{0}(r_{0}) lies inside S_{1}(r_{1}) and X_{0} for every pair, so "
                            "every state has entered at t* = 0",
                            from.name, to.name);
    pa.explanation = detail::explain_initial_inside(whole_range);
    return pa;
  }
  // Where the tube leaves X_i for the whole R_i (once per tube and `from`): every box and point
  // below lies in R_i, and their X_i checks start there.
  std::call_once(T.x->whole_once, [&] {
    RoundUpward up;
    const RefBox whole = ref_box(Ri, Rj);
    const BoxTerms bt(whole, T.in.ri_origin);
    XProgress xp;
    xp.key(whole);
    xp.shown_to(T, bt, T.samples == 0 ? 0 : T.samples - 1);
    T.x->whole = xp.shown;
  });
  XProgress x_progress;
  x_progress.floor = T.x->whole;
  // 1. The whole product R_i × R_j.
  {
    RoundUpward up;
    const BoxScan bs = scan_box(T, ref_box(Ri, Rj), horizon, &x_progress);
    if (bs.entered) {
      pa.verdict = Consistency::Consistent;
      pa.shape = ProductShape::Product;
      pa.from_refs = from.references;
      pa.to_refs = to.references;
      pa.entry_upper = T.times[bs.entry_sample];
      pa.entry_lower = T.times[bs.first_possible];
      pa.reason = fmt::format(
          "R^ij = R_{0} x R_{1}: the whole product box lies in the polytope of t* = {2:.4g} s (exact box test)",
          from.name, to.name, pa.entry_upper);
      pa.explanation = detail::explain_entered(from, to, T, whole_range, bs.entry_sample);
      if (T.split) {
        pa.reason += "; " + T.split_note;
        pa.inside_at_t_star = false;
      }
      return pa;
    }
  }
  // 2. A grid of reference pairs (unbounded coordinates capped) to find consistent pairs.
  const Eigen::Index dims = mi + mj;
  Eigen::VectorXd glo(dims), ghi(dims);
  glo << Ri.lower(), Rj.lower();
  ghi << Ri.upper(), Rj.upper();
  for (Eigen::Index l = 0; l < dims; ++l) {
    glo(l) = std::max(glo(l), -options.unbounded_cap);
    ghi(l) = std::min(ghi(l), options.unbounded_cap);
    if (glo(l) > ghi(l)) glo(l) = ghi(l);
  }
  int N = options.grid_points;
  while (std::pow(static_cast<double>(N), static_cast<double>(dims)) > static_cast<double>(options.grid_budget) && N > 2) --N;
  if (N > 3 && N % 2 == 0) --N;  // odd: the grid contains the centre of the box
  std::size_t total = 1;
  for (Eigen::Index l = 0; l < dims; ++l) total *= static_cast<std::size_t>(N);
  std::vector<Eigen::VectorXd> good;  // consistent (r_i, r_j), stacked, in grid order
  // Grid points and the seed below all lie in the capped box: skip both when no point of it
  // can be consistent (the Unknown pairs otherwise pay the whole grid for nothing).
  const detail::FastPaths fast = detail::fast_paths();
  const bool may_enter =
      !fast.box_prefilter || box_may_enter(T, RefBox{glo.head(mi), ghi.head(mi), glo.tail(mj), ghi.tail(mj)}, horizon);
  if (may_enter) {
    Eigen::VectorXd p(dims);
    std::size_t ri_count = 1;
    for (Eigen::Index l = 0; l < mi; ++l) ri_count *= static_cast<std::size_t>(N);
    const std::size_t rj_count = total / ri_count;
    RoundUpward up;
    // The N values of each coordinate, once (the same expression as per point before).
    Eigen::MatrixXd values(N, dims);
    for (Eigen::Index l = 0; l < dims; ++l)
      for (int q = 0; q < N; ++q)
        values(q, l) = std::clamp(glo(l) + (ghi(l) - glo(l)) * static_cast<double>(q) / static_cast<double>(N - 1),
                                  glo(l), ghi(l));
    // Grid point idx has r_i in its first mi digits (base N) and r_j in the rest. The scan goes
    // r_i by r_i: where the tube leaves X_i and the tube terms of the entry rows depend on r_i
    // alone, so they are found once per r_i value and serve each of its r_j (EntryScanner, the
    // same answers as scan_point). The consistent points are kept in grid order.
    std::vector<std::pair<std::size_t, Eigen::VectorXd>> found;
    detail::EntryScanner scanner(T);
    std::vector<double> eq_out_part;
    bool eq_inside = false;
    Eigen::Index eq_first = 0;
    std::size_t x_fail = 0;
    for (std::size_t ri_idx = 0; ri_idx < ri_count; ++ri_idx) {
      bool started = false;
      for (std::size_t rj_idx = 0; rj_idx < rj_count; ++rj_idx) {
        const std::size_t idx = ri_idx + ri_count * rj_idx;
        std::size_t rem = idx;
        for (Eigen::Index l = 0; l < dims; ++l) {
          p(l) = values(static_cast<Eigen::Index>(rem % static_cast<std::size_t>(N)), l);
          rem /= static_cast<std::size_t>(N);
        }
        // Cheap filter first: pairs whose equilibrium provably never enters S_j are skipped
        // (the table's precomputed rows of the equilibrium witness, evaluated upward).
        if (T.eq_fast && fast.equilibrium_filter) {
          if (rj_idx == 0) {  // the rows' r_i terms, once per r_i
            eq_out_part.resize(static_cast<std::size_t>(T.eq_out.rows()));
            for (Eigen::Index q = 0; q < T.eq_out.rows(); ++q)
              eq_out_part[static_cast<std::size_t>(q)] = detail::row_ri_part(T.eq_out, q, p.data());
            // The rows of eq_in have no r_j terms (x*(r_i) in S_i): one verdict per r_i.
            eq_inside = true;
            for (Eigen::Index q = 0; q < T.eq_in.rows() && eq_inside; ++q)
              eq_inside = detail::row_holds(T.eq_in, q, p.data(), p.data() + mi);
          }
          // Any row of eq_out shows it.
          const bool hopeless = eq_inside && detail::some_row(T.eq_out.rows(), eq_first, [&](Eigen::Index q) {
            return detail::row_holds_from(T.eq_out, q, eq_out_part[static_cast<std::size_t>(q)], p.data() + mi);
          });
          if (hopeless) continue;
        }
        if (!started) {
          // Other targets of this tube may have met this r_i already (their grids share values).
          const auto known = T.x->failures.find(p.data(), mi);
          const std::size_t xf = known ? *known : detail::first_x_failure(T, p.data(), T.x->whole);
          if (!known) T.x->failures.insert(p.data(), mi, xf);
          scanner.reset(p.data(), xf);
          x_fail = xf;
          started = true;
        }
        const bool entered = fast.entry_scanner
                                 ? scanner.entered(p.data() + mi, horizon)
                                 : detail::scan_point(T, p.data(), p.data() + mi, horizon, {&x_fail, false}).entered;
        if (entered) found.emplace_back(idx, p);
      }
    }
    std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto& f : found) good.push_back(std::move(f.second));
  }
  std::optional<Eigen::VectorXd> seed_point;  // the seed below, when one was tried
  // 2b. A seed the grid may miss: r_i placing the equilibrium at the centre of S_j(r_j) (least
  //     squares over the tracked coordinates that S_j bounds), r_j at the centre of R_j.
  {
    const Eigen::VectorXd rj_mid = (glo.tail(mj) + ghi.tail(mj)) * 0.5;
    const auto tp = detail::tracked_position(from);
    std::vector<Eigen::Index> rows;
    std::vector<double> target;
    for (const auto& e : to.initial_base.blocks()) {
      Eigen::VectorXd c;
      if (const auto* b = std::get_if<Box>(&e.set)) {
        c = Eigen::VectorXd::Constant(b->dim(), std::numeric_limits<double>::quiet_NaN());
        for (Eigen::Index l = 0; l < b->dim(); ++l)
          if (std::isfinite(b->lower()(l)) && std::isfinite(b->upper()(l))) c(l) = 0.5 * (b->lower()(l) + b->upper()(l));
      } else if (const auto* z = std::get_if<Ball>(&e.set)) {
        c = z->center();
      } else if (const auto* zz = std::get_if<Zonotope>(&e.set)) {
        c = zz->center();
      } else {
        continue;
      }
      for (std::size_t l = 0; l < e.coords.size(); ++l) {
        const Eigen::Index x = e.coords[l];
        const double v = c(static_cast<Eigen::Index>(l));
        if (std::isnan(v) || tp[static_cast<std::size_t>(x)] < 0) continue;
        rows.push_back(x);
        target.push_back(v + (mj > 0 ? to.initial_shift.row(x).dot(rj_mid) : 0.0));
      }
    }
    if (may_enter && !rows.empty() && mi > 0) {
      Eigen::MatrixXd Ei(static_cast<Eigen::Index>(rows.size()), mi);
      Eigen::VectorXd bi(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t q = 0; q < rows.size(); ++q) {
        Ei.row(static_cast<Eigen::Index>(q)) = from.equilibrium_map.row(rows[q]);
        bi(static_cast<Eigen::Index>(q)) = target[q] - from.equilibrium_offset(rows[q]);
      }
      Eigen::VectorXd ri = Ei.completeOrthogonalDecomposition().solve(bi);
      for (Eigen::Index l = 0; l < mi; ++l) ri(l) = std::isfinite(ri(l)) ? std::clamp(ri(l), glo(l), ghi(l)) : glo(l);
      Eigen::VectorXd seed(dims);
      seed << ri, rj_mid;
      seed_point = seed;
      RoundUpward up;
      const auto ps = detail::scan_point(T, seed.data(), seed.data() + mi, horizon);
      if (ps.entered) good.push_back(seed);
    }
  }
  if (good.empty()) {
    // 2c. Every pair inconsistent: one initial state leaves X_i before it can enter S_j. Tried
    //     after the grid: a pair with a proven consistent grid point has no such witness, and
    //     the witness search costs as much as the grid.
    // A witness leaves X_i within the tube's samples; when the tube shows X_i on all of them
    //     for the whole R_i (XRows::whole), no trajectory from S_i leaves it there, so the search
    //     would find none and is not run.
    const bool x_shown_throughout = T.samples > 0 && T.x->whole + 1 >= T.samples;
    if (auto ew = x_shown_throughout ? std::nullopt
                                     : detail::exit_witness_box(from, to, tube, T, Ri.lower(), Ri.upper(), Rj.lower(),
                                                                Rj.upper(), 0, detail::kExitScanSamples)) {
      pa.verdict = Consistency::NotConsistent;
      pa.shape = ProductShape::Empty;
      pa.witness = ew->x0;
      pa.reason = fmt::format("R^ij is empty: for every (r_{}, r_{}), {}", from.name, to.name, ew->reason);
      pa.explanation = detail::explain_exit(from, T, whole_range, ew->row, ew->time, ew->excess);
      return pa;
    }
    pa.verdict = Consistency::Unknown;
    pa.shape = ProductShape::Empty;
    pa.reason = fmt::format("no reference pair of a {}-point grid over R_{} x R_{} was proven consistent", total,
                            from.name, to.name);
    // What limits the pairs closest to a decision: the centre of the (capped) reference box and
    // the seed of 2b, whichever comes closer (the larger margin).
    {
      std::vector<Eigen::VectorXd> points{0.5 * (glo + ghi)};
      if (seed_point) points.push_back(*seed_point);
      for (const auto& q : points) {
        const Explanation e = detail::explain_undecided(from, to, tube, T, detail::RefRange::point(q.head(mi), q.tail(mj)), horizon);
        if (pa.explanation.set == DecidingSet::None || (!std::isnan(e.margin) && !(e.margin <= pa.explanation.margin)))
          pa.explanation = e;
      }
    }
    return pa;
  }
  pa.verdict = Consistency::Consistent;
  // 3. Candidate product: the hull of the consistent grid pairs, grown face by face.
  auto split = [&](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    return RefBox{lo.head(mi), hi.head(mi), lo.tail(mj), hi.tail(mj)};
  };
  Eigen::VectorXd hlo = good[0], hhi = good[0];
  for (const auto& g : good) {
    hlo = hlo.cwiseMin(g);
    hhi = hhi.cwiseMax(g);
  }
  Eigen::VectorXd full_lo(dims), full_hi(dims);
  full_lo << Ri.lower(), Rj.lower();
  full_hi << Ri.upper(), Rj.upper();
  // The entry sample of the last box proven by box_ok. grow only tests boxes that contain the
  // last proven one, and a box that contains another cannot enter before it (its rows hold at a
  // sample only if they hold for the smaller box), so the scans start there.
  std::size_t proven_entry = 0;
  auto box_ok = [&](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    RoundUpward up;
    const BoxScan bs = scan_box(T, split(lo, hi), horizon, &x_progress, proven_entry);
    if (bs.entered) proven_entry = bs.entry_sample;
    return bs.entered;
  };
  // Grows each face outward (towards the reference box, or to infinity when the capped grid
  // touched an unbounded side), keeping the box proven consistent. The rows are monotone in each
  // face, so face_limit proposes the farthest position in one pass over the table; the proposal
  // is kept only once scan_box proves it (upward rounding), else a slightly shorter one, else
  // bisection between the last proven position and the proposal.
  // A face is settled once it provably has no room beyond the tolerance: a second round, after
  // the other faces grew, cannot move it, because a larger box's faces can only move less (its
  // points include the smaller box's, so each row's maximum over it is no smaller). Settled are
  // faces with no room, faces accepted within the tolerance of face_limit's proposal (the
  // farthest position up to its rounding), and faces whose bisection converged (its bad end
  // fails for the larger boxes too). The second round visits only the others (an unbounded
  // proposal replaced by a finite one, a proposal accepted at a fraction farther from it, a
  // bisection stopped by its iteration cap, NaN).
  auto grow = [&](Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
    std::vector<char> settled(static_cast<std::size_t>(2 * dims), 0);
    for (int round = 0; round < 2; ++round)
      for (Eigen::Index l = 0; l < dims; ++l)
        for (int side = 0; side < 2; ++side) {
          char& done = settled[static_cast<std::size_t>(2 * l + side)];
          if (done) continue;
          double& v = side ? hi(l) : lo(l);
          const double limit = side ? full_hi(l) : full_lo(l);
          if (v == limit) continue;
          const double keep = v;
          const double proposal = face_limit(T, split(lo, hi), l, side == 1, horizon, proven_entry, x_progress);
          double far = side ? std::min(limit, proposal) : std::max(limit, proposal);
          if (!(side ? far > keep : far < keep)) {  // no room (or NaN: tried again in round 2)
            done = !std::isnan(far);
            continue;
          }
          // Room below the bisection's tolerance: the face is where it can be pushed to (the
          // tries below would fail at the threshold and the bisection would not start).
          if (std::isfinite(far) && std::abs(far - keep) <= kFaceTolerance * std::max(1.0, std::abs(keep))) {
            done = 1;
            continue;
          }
          bool moved = false, substituted = false;
          if (std::isinf(far)) {
            v = far;
            if (box_ok(lo, hi)) continue;
            // (far is infinite only when the limit is) an unbounded proposal that does not
            // verify: search a finite one below
            far = keep + (side ? 1.0 : -1.0) * 4.0 * options.unbounded_cap;
            substituted = true;
          }
          // Not the proposal itself: rows of open sets are strict, and at the threshold they fail.
          for (double f : {1.0 - 1e-12, 1.0 - 1e-9, 1.0 - 1e-6}) {
            v = keep + (far - keep) * f;
            if (box_ok(lo, hi)) {
              moved = true;
              done = !substituted && std::abs(far - v) <= kFaceTolerance * std::max(1.0, std::abs(v));
              break;
            }
          }
          if (moved) continue;
          // Bisection to a relative kFaceTolerance of the face position between keep (proven) and
          // far (whose fractions above failed, and so does every position beyond them).
          double good_v = keep, bad_v = far;
          auto converged = [&] { return std::abs(bad_v - good_v) <= kFaceTolerance * std::max(1.0, std::abs(good_v)); };
          for (int it = 0; it < 40 && !converged(); ++it) {
            const double mid = 0.5 * (good_v + bad_v);
            v = mid;
            if (box_ok(lo, hi)) good_v = mid; else bad_v = mid;
          }
          v = good_v;
          done = converged();
        }
  };
  bool hull_ok = box_ok(hlo, hhi);
  if (hull_ok) {
    grow(hlo, hhi);
    RoundUpward up;
    // (the last box proven: its entry is proven_entry, as scanning from 0 would find it)
    const BoxScan bs = scan_box(T, split(hlo, hhi), horizon, &x_progress, proven_entry);
    pa.shape = ProductShape::Product;
    pa.from_refs = Box(hlo.head(mi), hhi.head(mi));
    pa.to_refs = Box(hlo.tail(mj), hhi.tail(mj));
    pa.entry_upper = T.times[bs.entry_sample];
    pa.entry_lower = T.times[bs.first_possible];
    pa.reason = fmt::format(
        "R^ij = {} x {} (up to the approximation): this product is proven consistent (exact box test at t* = {:.4g} "
        "s), contains every consistent pair of a {}-point grid, and each face was pushed out until it failed",
        box_str(hlo.head(mi), hhi.head(mi)), box_str(hlo.tail(mj), hhi.tail(mj)), pa.entry_upper, total);
    pa.explanation = detail::explain_entered(from, to, T, detail::RefRange{hlo.head(mi), hhi.head(mi), hlo.tail(mj), hhi.tail(mj)},
                                             bs.entry_sample);
    if (T.split) {
      pa.reason += "; " + T.split_note;
      pa.inside_at_t_star = false;
    }
    return pa;
  }
  // 4. NotProduct: (a,b), (c,d) consistent and (a,d) provably not.
  std::vector<std::size_t> cand;
  for (Eigen::Index l = 0; l < dims; ++l) {
    std::size_t amin = 0, amax = 0;
    for (std::size_t q = 0; q < good.size(); ++q) {
      if (good[q](l) < good[amin](l)) amin = q;
      if (good[q](l) > good[amax](l)) amax = q;
    }
    cand.push_back(amin);
    cand.push_back(amax);
  }
  std::mt19937_64 rng(12345);
  for (int q = 0; q < 24 && !good.empty(); ++q) cand.push_back(std::uniform_int_distribution<std::size_t>(0, good.size() - 1)(rng));
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  // Every candidate r_i lies in the capped box inside R_i: when the tube shows X_i on all its
  // segments for the whole R_i (XRows::whole), no trajectory leaves X_i within the samples, so
  // the exit witness search cannot succeed and is not run (as in step 2c).
  // The search asks only for verdicts (reasons and explanations cost a pass over the whole
  // table per undecided point); the one pair that settles it is decided again with them. The
  // reported pair is the first failing y of the last x that has one, so x runs backwards and
  // the search stops there.
  detail::PointAsk ask;
  ask.exit_witness = !(T.samples > 0 && T.x->whole + 1 >= T.samples);
  ask.reasons = false;
  // Only NotConsistent matters here, and a pair with S_i(r_i) inside S_j(r_j) and X_i has no
  // (sound) witness: its initial-set test, interval arithmetic, is skipped.
  ask.inside = false;
  for (auto xi = cand.rbegin(); xi != cand.rend() && pa.shape != ProductShape::NotProduct; ++xi)
    for (std::size_t y : cand) {
      const std::size_t x = *xi;
      if (x == y) continue;
      const Eigen::VectorXd a = good[x].head(mi), d = good[y].tail(mj);
      if (detail::decide(from, to, tube, T, a, d, horizon, ask).verdict != Consistency::NotConsistent) continue;
      detail::PointAsk with_reasons = ask;
      with_reasons.reasons = true;
      with_reasons.inside.reset();
      const ConsistencyResult r = detail::decide(from, to, tube, T, a, d, horizon, with_reasons);
      if (r.verdict == Consistency::NotConsistent) {
        pa.shape = ProductShape::NotProduct;
        pa.witness = r.witness;
        pa.explanation = r.explanation;  // the pair (a, d) that fails, and why
        pa.reason = fmt::format(
            "R^ij is not a product: ({0}, {1}) and ({2}, {3}) are proven consistent but ({0}, {3}) is not: {4}",
            vec_str(a), vec_str(good[x].tail(mj)), vec_str(good[y].head(mi)), vec_str(d), r.reason);
        break;
      }
    }
  if (pa.shape != ProductShape::NotProduct) {
    pa.shape = ProductShape::Unknown;
    pa.reason = fmt::format(
        "{} of {} grid pairs are proven consistent, but neither a product box containing them nor a NotProduct witness "
        "was found",
        good.size(), total);
    pa.explanation.set = DecidingSet::R;
  }
  // 5. Optionally, a product box inside R^ij, grown from the consistent grid pair closest to the
  //    centroid of the consistent pairs.
  if (options.largest_product_when_not_product) {
    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(dims);
    for (const auto& g : good) centroid += g;
    centroid /= static_cast<double>(good.size());
    std::size_t best = 0;
    for (std::size_t q = 0; q < good.size(); ++q)
      if ((good[q] - centroid).squaredNorm() < (good[best] - centroid).squaredNorm()) best = q;
    Eigen::VectorXd lo = good[best], hi = good[best];
    proven_entry = 0;  // a new start: a point, not the boxes proven before
    grow(lo, hi);
    RoundUpward up;
    const BoxScan bs = scan_box(T, split(lo, hi), horizon, &x_progress, proven_entry);
    if (bs.entered) {
      pa.largest_product = std::make_pair(Box(lo.head(mi), hi.head(mi)), Box(lo.tail(mj), hi.tail(mj)));
      pa.entry_upper = T.times[bs.entry_sample];
      pa.entry_lower = T.times[bs.first_possible];
      pa.reason += fmt::format("; a product inside R^ij (beyond the paper): {} x {}", box_str(lo.head(mi), hi.head(mi)),
                               box_str(lo.tail(mj), hi.tail(mj)));
    }
  }
  return pa;
}

}  // namespace switchyard::reach
