// Scanning a table over a box of reference pairs. docs/reach.md, "The layers".
#include "box_scan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "fast_paths.hpp"
#include "internal.hpp"
#include "row_order.hpp"

namespace switchyard::reach::detail {

void XProgress::key(const RefBox& b) {
  if (lo_i.size() == b.lo_i.size() && lo_i == b.lo_i && hi_i == b.hi_i) return;
  *this = XProgress{b.lo_i, b.hi_i, floor, false, floor};
}

bool XProgress::shown_to(const PairTable& t, const BoxUpper& bu, std::size_t need) {
  while (shown < need) {
    if (failed) return false;
    for (Eigen::Index q = 0; q < t.n_x; ++q)
      if (!bu.holds(t.x->rows, static_cast<Eigen::Index>(shown) * t.n_x + q)) {
        failed = true;
        return false;
      }
    ++shown;
  }
  return true;
}

namespace {

// The first segment before the entry sample that is not proven disjoint from the closure of
// S_j for the whole box (the entry's lower bound).
std::size_t first_possible_box(const PairTable& t, const BoxUpper& bu, std::size_t entry_sample) {
  if (t.split) return 0;  // the states already in S_j entered at t = 0
  std::vector<double> out_target(static_cast<std::size_t>(t.n_out));
  for (Eigen::Index q = 0; q < t.n_out; ++q) out_target[static_cast<std::size_t>(q)] = bu.target(target_part(t.out, q));
  for (std::size_t seg = 0; seg < entry_sample; ++seg) {
    bool disjoint = false;
    for (Eigen::Index q = 0; q < t.n_out && !disjoint; ++q)
      disjoint = bu.holds(t.out, seg, q, out_target[static_cast<std::size_t>(q)]);
    if (!disjoint) return seg;
  }
  return entry_sample;
}

}  // namespace

BoxScan scan_box(const PairTable& t, const RefBox& b, double horizon, XProgress* xp, std::size_t start) {
  BoxScan bs;
  const std::size_t K = t.samples;
  const BoxUpper bu(b, t.in.ri_origin);
  XProgress local;
  XProgress& x = xp ? *xp : local;
  x.key(b);
  Eigen::Index first_in = 0;
  std::vector<double> in_target(static_cast<std::size_t>(t.n_in));
  for (Eigen::Index q = 0; q < t.n_in; ++q) in_target[static_cast<std::size_t>(q)] = bu.target(target_part(t.in, q));
  // Block skipping: blocks where some entry row exceeds its bound somewhere in the box.
  const bool skip_blocks = fast_paths().block_skipping && t.n_in > 0 && b.finite();
  FailingBlocks blocks(t.in, BlockFailure::Somewhere);
  if (skip_blocks) {
    blocks.set_ri(b.lo_i.data(), b.hi_i.data());
    blocks.set_target([&](Eigen::Index q) { return bu.target(target_part(t.in, q)); });  // (its maximum, rounded down)
  }
  auto block_fails = [&](std::size_t k, Eigen::Index q) { return blocks.fails(k, q); };
  for (std::size_t s = start; s < K; ++s) {
    if (t.times[s] > horizon) break;
    const std::size_t need = std::max<std::size_t>(s, 1);
    if (need > K - 1) break;
    // (a passed block's X_i rows are checked at the next sample examined: shown_to resumes)
    if (pass_failing_block(s, start, K, t.n_in, first_in, skip_blocks, block_fails)) continue;
    if (!x.shown_to(t, bu, need)) break;
    if (!t.time_ok[s]) continue;
    auto in_holds = [&](Eigen::Index q) { return bu.holds(t.in, s, q, in_target[static_cast<std::size_t>(q)]); };
    if (all_rows_hold(t.n_in, first_in, in_holds)) {
      bs.entered = true;
      bs.entry_sample = s;
      break;
    }
  }
  if (bs.entered) bs.first_possible = first_possible_box(t, bu, bs.entry_sample);
  return bs;
}

namespace {

// The largest v ≥ cur such that  c v + d |v − o| ≤ R, given that it holds at cur (−inf when it
// does not hold at cur, +inf when it holds for every larger v). Round to nearest: a proposal.
double row_threshold_up(double c, double d, double o, double cur, double R) {
  auto at = [&](double x) { return c * x + d * std::abs(x - o); };
  if (std::isnan(R) || !(at(cur) <= R)) return -kInf;
  if (c + d <= 0.0) return kInf;
  const double v1 = (R + d * o) / (c + d);
  if (v1 >= o) return v1;
  return (c - d > 0.0) ? (R - d * o) / (c - d) : cur;
}

// One face of a box (coordinate l of (r_i, r_j), upper or lower side) and the thresholds of
// rows in it. Each row is monotone in the face position (term_max of a convex term), so its
// threshold is where it stops holding. Lower faces are handled mirrored (x = −v), so "outward"
// is always "up". Round to nearest.
struct Face {
  const PairTable& t;
  const RefBox& b;
  Eigen::Index l;
  bool upper;
  bool on_i;
  Eigen::Index ci;     // the coordinate within r_i or r_j
  double cur, fixed;   // the face's position and the opposite side's
  BoxUpper bu;         // (round to nearest, as this proposal is computed)
  std::vector<double> target_rest;  // per entry row: its target terms but l's (the same at every sample)

  Face(const PairTable& t_, const RefBox& b_, Eigen::Index l_, bool upper_)
      : t(t_), b(b_), l(l_), upper(upper_), on_i(l_ < t_.mi), ci(on_i ? l_ : l_ - t_.mi), bu(b_, t_.in.ri_origin) {
    const Eigen::VectorXd& lo = on_i ? b.lo_i : b.lo_j;
    const Eigen::VectorXd& hi = on_i ? b.hi_i : b.hi_j;
    cur = upper ? hi(ci) : lo(ci);
    fixed = upper ? lo(ci) : hi(ci);
    target_rest.resize(static_cast<std::size_t>(t.n_in));
    for (Eigen::Index q = 0; q < t.n_in; ++q) target_rest[static_cast<std::size_t>(q)] = bu.target(target_part(t.in, q), l);
  }
  // The threshold of a row whose terms in l are c v + d |v − o| and whose other terms leave R.
  double threshold(double cl, double dl, double ol, double R) const {
    // term_max takes the larger of the two ends: the fixed side must hold as well.
    if (!(term_max(cl, dl, fixed, fixed, ol) <= R)) return -kInf;
    return upper ? row_threshold_up(cl, dl, ol, cur, R) : row_threshold_up(-cl, dl, -ol, -cur, R);
  }
  double linear(const LinearRows& L, Eigen::Index row) const {
    const LinearRow r = row_of(L, row);
    const double R = r.rhs - bu.linear(r, l);
    return on_i ? threshold(r.alpha()[ci], r.d_i()[ci], L.ri_origin(ci), R) : threshold(r.beta()[ci], r.d_j()[ci], 0.0, R);
  }
  // Entry row q at sample s.
  double entry(std::size_t s, Eigen::Index q) const {
    const TubePart p = tube_part(t.in, s, q);
    const double R = t.in.b(q) - (bu.tube(p, on_i ? ci : -1) + target_rest[static_cast<std::size_t>(q)]);
    if (on_i) return threshold(p.alpha()[ci], p.d()[ci], t.in.ri_origin(ci), R);
    const TargetPart g = target_part(t.in, q);
    return threshold(g.beta()[ci], g.d_j()[ci], 0.0, R);
  }
  // An upper bound of row q's thresholds over block k of samples, in the outward coordinate u
  // (u = v upper, −v lower): with c ≥ c_min, d ≥ d_min and the other terms ≥ rest_min there, the
  // row's value at u ≥ u0 = max(cur, o, 0) is at least (c_min + d_min) u − d_min o + rest_min,
  // which passes b beyond u* = (b − rest_min + d_min o) / (c_min + d_min) (when c_min + d_min
  // > 0); so no threshold of the block exceeds max(u0, u*).
  double block_cap(std::size_t k, Eigen::Index q) const {
    const BlockPart B = block_part(t.in, k, q);
    const Eigen::Index mi = t.mi;
    double rest = target_rest[static_cast<std::size_t>(q)] + B.kappa_min();
    for (Eigen::Index m = 0; m < mi; ++m) {
      if (on_i && m == ci) continue;
      const double lo_m = b.lo_i(m), hi_m = b.hi_i(m), o = t.in.ri_origin(m), d = B.d_min(m);
      rest += std::max(std::min(B.alpha_min(m) * lo_m, B.alpha_max(m) * lo_m) + d * std::abs(lo_m - o),
                       std::min(B.alpha_min(m) * hi_m, B.alpha_max(m) * hi_m) + d * std::abs(hi_m - o));
    }
    double cmin, cmax, dmin, o;
    if (on_i) {
      cmin = B.alpha_min(ci);
      cmax = B.alpha_max(ci);
      dmin = B.d_min(ci);
      o = t.in.ri_origin(ci);
    } else {
      const TargetPart g = target_part(t.in, q);
      cmin = cmax = g.beta()[ci];
      dmin = g.d_j()[ci];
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
  }
};

}  // namespace

// The max over samples s of the min of the thresholds of s's entry rows and of the X_i rows of
// the segments before s. Blocks of samples whose thresholds cannot beat the best so far are
// passed (Face::block_cap, with a margin far above rounding: the proposal is the same). For r_j
// faces the X_i rows do not involve the face: they only cut the scan where X_i is no longer
// shown (xp, extended here).
double face_limit(const PairTable& t, const RefBox& b, Eigen::Index l, bool upper, double horizon, std::size_t start,
                  XProgress& xp) {
  const Face face(t, b, l, upper);
  const bool finite_box = b.finite();
  auto block_passes = [&](std::size_t k, double best_now, Eigen::Index& first) {
    if (!finite_box || t.n_in == 0 || !std::isfinite(best_now)) return false;
    const double below = best_now - 1e-9 * std::max(1.0, std::abs(best_now));
    return some_row(t.n_in, first, [&](Eigen::Index q) { return face.block_cap(k, q) < below; });
  };
  const std::size_t K = t.samples;
  double best = -kInf;     // outward coordinates
  double x_prefix = kInf;  // min threshold over the X_i rows of segments [0, checked_x)
  // X_i rows on segments before XRows::whole hold on the whole R_i (xp.floor): their thresholds
  // lie beyond R_i's face, where the face stops anyway.
  std::size_t checked_x = face.on_i ? std::min(xp.floor, K == 0 ? 0 : K - 1) : 0;
  Eigen::Index first_in = 0, first_block = 0;
  std::size_t passed_to = 0;  // samples before it lie in a block that cannot beat best
  constexpr std::size_t kB = DirectionRows::kBlock;
  std::optional<BoxUpper> bu_up;  // for r_j faces: X_i shown as scan_box shows it
  if (!face.on_i) {
    RoundUpward up;
    bu_up.emplace(b, t.in.ri_origin);
    xp.key(b);
  }
  for (std::size_t s = 0; s < K; ++s) {
    if (t.times[s] > horizon) break;
    const std::size_t need = std::max<std::size_t>(s, 1);
    if (need > K - 1) break;
    if (face.on_i) {
      for (; checked_x < need; ++checked_x)
        for (Eigen::Index q = 0; q < t.n_x; ++q)
          x_prefix = std::min(x_prefix, face.linear(t.x->rows, static_cast<Eigen::Index>(checked_x) * t.n_x + q));
    } else if (s >= start) {
      RoundUpward up;
      if (!xp.shown_to(t, *bu_up, need)) x_prefix = -kInf;
    }
    if (x_prefix <= best) break;  // x_prefix only decreases: no later sample does better
    if (s < start || !t.time_ok[s]) continue;
    if (s >= passed_to && (s % kB == 0 || s == start) && block_passes(s / kB, best, first_block))
      passed_to = (s / kB + 1) * kB;
    if (s < passed_to) continue;
    // A sample whose entry rows cannot beat `best` changes nothing, whichever row shows it: in
    // row order, the min of the thresholds until one is at most best.
    double e = kInf;
    bool first_row = true;
    some_row(t.n_in, first_in, [&](Eigen::Index q) {
      const double v = face.entry(s, q);
      e = first_row ? v : std::min(e, v);
      first_row = false;
      return !(e > best);
    });
    best = std::max(best, std::min(e, x_prefix));
  }
  return upper ? best : -best;
}

bool box_may_enter(const PairTable& t, const RefBox& b, double horizon) {
  RoundDownward down;
  const BoxLower bl(b, t.in.ri_origin);
  // Entry rows: the tube terms at the sample, and the target terms (the same at every sample).
  std::vector<double> target_min(static_cast<std::size_t>(t.n_in));
  for (Eigen::Index q = 0; q < t.n_in; ++q) target_min[static_cast<std::size_t>(q)] = bl.target(target_part(t.in, q));
  auto in_may_hold = [&](std::size_t s, Eigen::Index q) {
    const double v = bl.tube(tube_part(t.in, s, q)) + target_min[static_cast<std::size_t>(q)];
    return !(v > t.in.b(q));  // NaN: may hold
  };
  // Block skipping: blocks where some entry row exceeds its bound at every point of the box.
  const bool skip_blocks = b.lo_i.allFinite() && b.hi_i.allFinite() && fast_paths().block_skipping && t.n_in > 0;
  FailingBlocks blocks(t.in, BlockFailure::Everywhere);
  if (skip_blocks) {
    blocks.set_ri(b.lo_i.data(), b.hi_i.data());
    blocks.set_target([&](Eigen::Index q) { return target_min[static_cast<std::size_t>(q)]; });
  }
  auto block_fails = [&](std::size_t k, Eigen::Index q) { return blocks.fails(k, q); };
  Eigen::Index first_in = 0;
  const std::size_t K = t.samples;
  // (X_i holds on the whole R_i, and so on this box, before XRows::whole)
  std::size_t checked_x = std::min(t.x->whole, K == 0 ? 0 : K - 1);
  for (std::size_t s = 0; s < K; ++s) {
    if (t.times[s] > horizon) return false;
    const std::size_t need = std::max<std::size_t>(s, 1);
    if (need > K - 1) return false;
    // (a passed block's X_i rows: at the next sample)
    if (pass_failing_block(s, 0, K, t.n_in, first_in, skip_blocks, block_fails)) continue;
    for (; checked_x < need; ++checked_x)
      for (Eigen::Index q = 0; q < t.n_x; ++q)
        if (!bl.may_hold(row_of(t.x->rows, static_cast<Eigen::Index>(checked_x) * t.n_x + q))) return false;
    if (!t.time_ok[s]) continue;
    bool all = true;
    for (Eigen::Index q = 0; q < t.n_in && all; ++q) all = in_may_hold(s, q);
    if (all) return true;
  }
  return false;
}

}  // namespace switchyard::reach::detail
