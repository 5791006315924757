// Explanations of the pair analysis' verdicts: which inequality decided or limited a verdict,
// and by how much (docs/graph.md, "Explanations"). Round to nearest throughout: the margins are
// for a reader; the verdicts rest on the upward-rounded scans of pair_table.cpp and
// pair_analysis.cpp, which these functions only retrace.
#include <switchyard/reach/explanation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include <fmt/format.h>

#include "explain_detail.hpp"
#include "internal.hpp"
#include "point_scan.hpp"

namespace switchyard::reach {

const char* to_string(DecidingSet s) {
  switch (s) {
    case DecidingSet::S_from: return "S_from";
    case DecidingSet::S_to: return "S_to";
    case DecidingSet::X_from: return "X_from";
    case DecidingSet::R: return "R";
    case DecidingSet::W: return "W";
    case DecidingSet::Horizon: return "horizon";
    case DecidingSet::None: break;
  }
  return "none";
}

const char* to_string(Hint h) {
  switch (h) {
    case Hint::FinerStep: return "finer-step";
    case Hint::LongerHorizon: return "longer-horizon";
    case Hint::TighterBallCover: return "tighter-ball-cover";
    case Hint::SplitStates: return "split-states";
    case Hint::None: break;
  }
  return "none";
}

namespace {

std::string refs_str(const std::vector<double>& lo, const std::vector<double>& hi) {
  std::string s = "[";
  for (std::size_t l = 0; l < lo.size(); ++l) {
    if (l) s += ", ";
    s += lo[l] == hi[l] ? fmt::format("{:.6g}", lo[l]) : fmt::format("[{:.6g}, {:.6g}]", lo[l], hi[l]);
  }
  return s + "]";
}

const char* hint_words(Hint h) {
  switch (h) {
    case Hint::FinerStep: return "a finer time step (the enclosure between samples loses the margin)";
    case Hint::LongerHorizon: return "a longer horizon (the tube was still shrinking when it ended)";
    case Hint::TighterBallCover: return "a tighter cover of the ball(s) of S_i (the cover costs more than the margin)";
    case Hint::SplitStates: return "splitting the states of S_i (the whole set fails the inequality in the approximation)";
    case Hint::None: break;
  }
  return "";
}

}  // namespace

std::string describe(const Explanation& e) {
  if (e.set == DecidingSet::None) return "no inequality decided";
  std::string s = fmt::format("deciding set {}", to_string(e.set));
  if (!e.inequality.empty()) s += fmt::format(", inequality {}", e.inequality);
  if (e.face >= 0) s += fmt::format(" (row {})", e.face);
  if (!std::isnan(e.margin))
    s += e.margin >= 0 ? fmt::format(", holds with margin {:.6g}", e.margin)
                       : fmt::format(", fails by {:.6g} (margin {:.6g})", -e.margin, e.margin);
  if (std::isinf(e.time_lower))
    s += ", forever";
  else if (!std::isnan(e.time_lower))
    s += e.time_lower == e.time_upper ? fmt::format(", at t = {:.6g} s", e.time_lower)
                                      : fmt::format(", on [{:.6g}, {:.6g}] s", e.time_lower, e.time_upper);
  if (!e.from_ref_lower.empty() || !e.to_ref_lower.empty())
    s += fmt::format(", r_i = {}, r_j = {}", refs_str(e.from_ref_lower, e.from_ref_upper),
                     refs_str(e.to_ref_lower, e.to_ref_upper));
  if (!std::isnan(e.cover_loss)) s += fmt::format("; the cover of S_i costs {:.6g} of it", e.cover_loss);
  if (e.hint != Hint::None) s += fmt::format("; would be decided by {}", hint_words(e.hint));
  return s;
}

namespace detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// max over [lo, hi] of c x + d |x − o| (d >= 0; a convex term, so at an end).
double term_over(double c, double d, double lo, double hi, double o) {
  auto at = [&](double x) -> double {
    if (std::isinf(x)) {
      const double coef = (x > 0 ? c : -c) + d;
      return coef > 0 ? kInf : (coef < 0 ? -kInf : 0.0);
    }
    return c * x + d * std::abs(x - o);
  };
  return std::max(at(lo), at(hi));
}

double norm_or_one(const Eigen::VectorXd& a) {
  const double n = a.norm();
  return n > 0 && std::isfinite(n) ? n : 1.0;
}

void set_refs(Explanation& e, const RefRange& r) {
  auto v = [](const Eigen::VectorXd& x) { return std::vector<double>(x.data(), x.data() + x.size()); };
  e.from_ref_lower = v(r.ri_lo);
  e.from_ref_upper = v(r.ri_hi);
  e.to_ref_lower = v(r.rj_lo);
  e.to_ref_upper = v(r.rj_hi);
}

// The inequality a·x_T + ar·r <= b in words: "v <= 2.05" for a coordinate's bound (with
// "+ shift r_j" when it moves), else "row q of SET".
std::string inequality(const SetpointMode& from, const Eigen::VectorXd& a, const Eigen::VectorXd& ar, double b,
                       const std::string& set, std::size_t q, int& coordinate) {
  coordinate = -1;
  Eigen::Index p = -1;
  for (Eigen::Index l = 0; l < a.size(); ++l)
    if (a(l) != 0.0) {
      if (p >= 0) {
        p = -2;
        break;
      }
      p = l;
    }
  const bool moving = ar.size() && ar.cwiseAbs().maxCoeff() != 0.0;
  if (p < 0) return fmt::format("row {} of {}{}", q, set, moving ? " (moving with r_j)" : "");
  const Eigen::Index c = from.tracked[static_cast<std::size_t>(p)];
  coordinate = static_cast<int>(c);
  const std::string name = c < static_cast<Eigen::Index>(from.state_names.size()) && !from.state_names[static_cast<std::size_t>(c)].empty()
                               ? from.state_names[static_cast<std::size_t>(c)]
                               : fmt::format("x[{}]", c);
  const double bound = b / a(p);
  return fmt::format("{} {} {:.6g}{} ({})", name, a(p) > 0 ? "<=" : ">=", bound, moving ? " + shift r_j" : "", set);
}

// Value and margin of entry row q at sample s over the range (max over the box).
double in_margin(const PairTable& t, std::size_t s, Eigen::Index q, const RefRange& r, double scale) {
  const double* c = t.in.tube(s, q);
  const double* g = t.in.target_row(q);
  const Eigen::Index mi = t.mi, mj = t.mj;
  double v = c[2 * mi];
  for (Eigen::Index l = 0; l < mi; ++l) v += term_over(c[l], c[mi + l], r.ri_lo(l), r.ri_hi(l), t.in.ri_origin(l));
  for (Eigen::Index l = 0; l < mj; ++l) v += term_over(g[l], g[mj + l], r.rj_lo(l), r.rj_hi(l), 0.0);
  return (t.in.b(q) - v) / scale;
}

// The same for X_i row q on segment seg.
double x_margin(const PairTable& t, std::size_t seg, Eigen::Index q, const RefRange& r, double scale) {
  const LinearRows& L = t.x->rows;
  const Eigen::Index row = static_cast<Eigen::Index>(seg) * t.n_x + q;
  const double* c = L.coef.data() + row * L.coef.cols();
  const Eigen::Index mi = t.mi;
  double v = 0.0;
  for (Eigen::Index l = 0; l < mi; ++l)
    v += term_over(c[l], c[mi + l], r.ri_lo(l), r.ri_hi(l), L.ri_origin.size() ? L.ri_origin(l) : 0.0);
  return (L.rhs(row) - v) / scale;
}

struct Tightest {
  Eigen::Index row = -1;
  double margin = kInf;
};

// norm_or_one of each row's normal, computed once per explanation rather than per sample.
std::vector<double> row_scales(const std::vector<Eigen::VectorXd>& normals) {
  std::vector<double> scale(normals.size());
  for (std::size_t q = 0; q < normals.size(); ++q) scale[q] = norm_or_one(normals[q]);
  return scale;
}

Tightest tightest_in(const PairTable& t, std::size_t s, const RefRange& r, const std::vector<double>& scale) {
  Tightest b;
  for (Eigen::Index q = 0; q < t.n_in; ++q) {
    const double m = in_margin(t, s, q, r, scale[static_cast<std::size_t>(q)]);
    if (b.row < 0 || m < b.margin) b = {q, m};
  }
  return b;
}

Tightest tightest_x(const PairTable& t, std::size_t seg, const RefRange& r, const std::vector<double>& scale) {
  Tightest b;
  for (Eigen::Index q = 0; q < t.n_x; ++q) {
    const double m = x_margin(t, seg, q, r, scale[static_cast<std::size_t>(q)]);
    if (b.row < 0 || m < b.margin) b = {q, m};
  }
  return b;
}

Explanation in_explanation(const SetpointMode& from, const SetpointMode& to, const PairTable& t, const RefRange& r,
                           std::size_t s, const Tightest& b) {
  Explanation e;
  e.set = DecidingSet::S_to;
  e.face = static_cast<int>(b.row);
  const auto u = static_cast<std::size_t>(b.row);
  e.inequality = b.row >= 0 ? inequality(from, t.in_a[u], t.in_ar[u], t.in_b[u], fmt::format("S_{}", to.name), u, e.coordinate)
                            : fmt::format("the ball test of S_{}", to.name);
  e.margin = b.row >= 0 ? b.margin : kNaN;
  e.time_lower = e.time_upper = t.times[s];
  set_refs(e, r);
  return e;
}

Explanation x_explanation(const SetpointMode& from, const PairTable& t, const RefRange& r, std::size_t seg,
                          const Tightest& b) {
  Explanation e;
  e.set = DecidingSet::X_from;
  e.face = static_cast<int>(b.row);
  const auto u = static_cast<std::size_t>(b.row);
  e.inequality = inequality(from, t.x_a[u], Eigen::VectorXd(), t.x_b[u], fmt::format("X_{}", from.name), u, e.coordinate);
  e.margin = b.margin;
  e.time_lower = t.times[seg];
  e.time_upper = t.times[seg + 1];
  set_refs(e, r);
  return e;
}

// Support of the initial error set, exactly (the blocks of S_i, shifted as Y0 is) minus that
// of Y0, its outer zonotope, in direction Φ(t_s)ᵀ a: what the cover costs an inequality with
// normal a at t_s. NaN when S_i has no ball (nothing to tighten) or a block it cannot measure.
double cover_loss(const SetpointMode& from, const ModeTube& tube, const Eigen::VectorXd& a, std::size_t s) {
  bool has_ball = false;
  for (const auto& b : from.initial_base.blocks()) has_ball = has_ball || std::holds_alternative<Ball>(b.set);
  if (!has_ball || s >= tube.size()) return kNaN;
  const Eigen::VectorXd v = tube.phi(s).mid.transpose() * a;
  const Zonotope y0(tube.y0_center, tube.y0_generators);
  const double outer = support(y0, v);
  const auto tp = tracked_position(from);
  double exact = 0.0;
  for (const auto& b : from.initial_base.blocks()) {
    Eigen::VectorXd d(static_cast<Eigen::Index>(b.coords.size()));
    for (std::size_t l = 0; l < b.coords.size(); ++l) {
      const Eigen::Index p = tp[static_cast<std::size_t>(b.coords[l])];
      d(static_cast<Eigen::Index>(l)) = p < 0 ? 0.0 : v(p);
    }
    if (const auto* x = std::get_if<Box>(&b.set)) exact += support(*x, d);
    else if (const auto* y = std::get_if<Ball>(&b.set)) exact += support(*y, d);
    else if (const auto* z = std::get_if<Zonotope>(&b.set)) exact += support(*z, d);
    else return kNaN;
  }
  // Y0 covers base_T + S r0 − offset_T.
  const Eigen::VectorXd shift = (tube.reference_origin.size() ? (tube.S * tube.reference_origin).eval()
                                                               : Eigen::VectorXd::Zero(tube.k).eval()) - tube.offset;
  exact += v.dot(shift);
  const double loss = outer - exact;
  return std::isfinite(loss) ? std::max(loss, 0.0) : kNaN;
}

// Segments [0, F) on which the scan's upward sums show X_i at the point r (0 for a range):
// there every row's margin is >= 0, so the search for a failing one can start at F. The
// margins sum the same products in the same order in round-to-nearest, and each rounded
// step is monotone, so a nearest sum is at most the upward one, which is at most the rhs.
std::size_t x_shown_before(const PairTable& t, const RefRange& r) {
  if (r.ri_lo != r.ri_hi || t.samples < 2) return 0;
  RoundUpward up;
  return first_x_failure(t, r.ri_lo.data(), 0);
}

// The margin of X_i row q at the point set of sample s (no segment enclosure), at the centre of
// the range's r_i.
double x_point_margin(const PairTable& t, const ModeTube& tube, Eigen::Index q, std::size_t s, const RefRange& r) {
  const auto u = static_cast<std::size_t>(q);
  const Eigen::VectorXd& a = t.x_a[u];
  double v = support(tube.point_set(s), a);
  if (tube.m > 0) {
    const Eigen::VectorXd ri = 0.5 * (r.ri_lo + r.ri_hi);
    const Eigen::VectorXd d = tube.reference_origin.size() ? (ri - tube.reference_origin).eval() : ri;
    v += a.dot(tube.point_map(s).mid * d);
  }
  return (t.x_b[u] - v) / norm_or_one(a);
}

}  // namespace

Explanation explain_entered(const SetpointMode& from, const SetpointMode& to, const PairTable& t, const RefRange& r,
                            std::size_t entry) {
  Explanation e = in_explanation(from, to, t, r, entry, tightest_in(t, entry, r, row_scales(t.in_a)));
  Tightest xb;
  std::size_t xseg = 0;
  const std::vector<double> x_scale = row_scales(t.x_a);
  for (std::size_t seg = 0; seg < entry && t.x; ++seg) {
    const Tightest b = tightest_x(t, seg, r, x_scale);
    if (b.row >= 0 && (xb.row < 0 || b.margin < xb.margin)) {
      xb = b;
      xseg = seg;
    }
  }
  if (xb.row >= 0 && (std::isnan(e.margin) || xb.margin < e.margin)) return x_explanation(from, t, r, xseg, xb);
  return e;
}

Explanation explain_undecided(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube, const PairTable& t,
                              const RefRange& r, double horizon, std::optional<std::size_t> x_fail_segment) {
  const std::size_t K = t.samples;
  if (K < 2) return {};
  // The last sample the scan considered.
  std::size_t last = 0;
  while (last + 1 < K && t.times[last + 1] <= horizon) ++last;
  // X_i: the first segment with a failing row (the upward scan's, when given).
  std::optional<std::size_t> xf = x_fail_segment;
  const std::vector<double> x_scale = row_scales(t.x_a);
  if (!xf && t.x)
    for (std::size_t seg = x_shown_before(t, r); seg + 1 < K && seg < std::max<std::size_t>(last, 1); ++seg)
      if (tightest_x(t, seg, r, x_scale).margin < 0) {
        xf = seg;
        break;
      }
  if (xf && *xf + 1 < K && t.n_x > 0) {
    const Tightest b = tightest_x(t, *xf, r, x_scale);
    Explanation e = x_explanation(from, t, r, *xf, b);
    const Eigen::VectorXd& a = t.x_a[static_cast<std::size_t>(b.row)];
    e.cover_loss = cover_loss(from, tube, a / norm_or_one(a), *xf);
    // The point sets at both ends of the segment: when they hold, the enclosure between them
    // loses the margin; when the worse of them holds with the cover's loss given back, the
    // cover does.
    const double ends = std::min(x_point_margin(t, tube, b.row, *xf, r), x_point_margin(t, tube, b.row, *xf + 1, r));
    if (ends >= 0)
      e.hint = Hint::FinerStep;
    else if (!std::isnan(e.cover_loss) && ends + e.cover_loss > 0)
      e.hint = Hint::TighterBallCover;
    else
      e.hint = Hint::SplitStates;
    return e;
  }
  // No entry: the closest approach of the entry rows up to the last sample.
  std::size_t best_s = 0;
  Tightest best;
  const std::vector<double> in_scale = row_scales(t.in_a);
  for (std::size_t s = 0; s <= last; ++s) {
    const Tightest b = tightest_in(t, s, r, in_scale);
    if (b.row >= 0 && (best.row < 0 || b.margin > best.margin)) {
      best = b;
      best_s = s;
    }
  }
  Explanation e = in_explanation(from, to, t, r, best_s, best);
  if (best.row >= 0) {
    const Eigen::VectorXd& a = t.in_a[static_cast<std::size_t>(best.row)];
    e.cover_loss = cover_loss(from, tube, a / norm_or_one(a), best_s);
  }
  const bool cut_by_horizon = last + 1 < K;
  if (cut_by_horizon || !tube.converged) {
    e.set = DecidingSet::Horizon;
    e.hint = Hint::LongerHorizon;
  } else if (!std::isnan(e.cover_loss) && !std::isnan(e.margin) && e.margin + e.cover_loss > 0) {
    e.hint = Hint::TighterBallCover;
  } else {
    // The tube converged: what is left of it is the disturbance's limit set.
    e.set = DecidingSet::W;
  }
  return e;
}

Explanation explain_equilibrium(const SetpointMode& from, const SetpointMode& to, const PairTable& t,
                                const RefRange& r) {
  Explanation e;
  e.set = DecidingSet::S_to;
  e.time_lower = e.time_upper = kInf;
  set_refs(e, r);
  // min over the range of c·x (0 when c = 0, −inf when unbounded that way).
  auto low = [](double c, double lo, double hi) { return c == 0.0 ? 0.0 : std::min(c * lo, c * hi); };
  std::size_t worst = 0;
  double margin = kInf;  // the least violation over the range: b − min of a·x*(r_i) + ar·r_j
  for (std::size_t q = 0; q < t.out_a.size(); ++q) {
    double v = 0.0;
    for (std::size_t p = 0; p < from.tracked.size(); ++p) {
      const double ap = t.out_a[q](static_cast<Eigen::Index>(p));
      if (ap == 0.0) continue;
      const Eigen::Index c = from.tracked[p];
      v += ap * from.equilibrium_offset(c);
      for (Eigen::Index l = 0; l < from.reference_dim(); ++l)
        v += low(ap * from.equilibrium_map(c, l), r.ri_lo(l), r.ri_hi(l));
    }
    for (Eigen::Index l = 0; l < t.out_ar[q].size(); ++l) v += low(t.out_ar[q](l), r.rj_lo(l), r.rj_hi(l));
    const double m = (t.out_b[q] - v) / norm_or_one(t.out_a[q]);
    if (m < margin) {
      margin = m;
      worst = q;
    }
  }
  if (t.out_a.empty() || !std::isfinite(margin)) return e;
  e.face = static_cast<int>(worst);
  e.margin = margin;
  e.inequality = inequality(from, t.out_a[worst], t.out_ar[worst], t.out_b[worst], fmt::format("closure of S_{}", to.name),
                            worst, e.coordinate);
  return e;
}

Explanation explain_initial_inside(const RefRange& r) {
  Explanation e;
  e.set = DecidingSet::S_from;
  e.inequality = "S_i(r_i) inside S_j(r_j) and X_i";
  e.time_lower = e.time_upper = 0.0;
  set_refs(e, r);
  return e;
}

Explanation explain_exit(const SetpointMode& from, const PairTable& t, const RefRange& r, std::size_t row, double time,
                         double excess) {
  Explanation e;
  e.set = DecidingSet::X_from;
  e.face = static_cast<int>(row);
  if (row < t.xout_a.size()) {
    e.inequality = inequality(from, t.xout_a[row], Eigen::VectorXd(), t.xout_b[row], fmt::format("closure of X_{}", from.name),
                              row, e.coordinate);
    e.margin = -excess / norm_or_one(t.xout_a[row]);
  }
  e.time_lower = e.time_upper = time;
  set_refs(e, r);
  return e;
}

}  // namespace detail
}  // namespace switchyard::reach
