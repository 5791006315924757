// The remainder fixed point (remainder_fixed_point.hpp): any mode, any remainder function, the
// verification by reach's own tube or by the base tube with the remainder's part superposed.

#include <switchyard/model/remainder_fixed_point.hpp>

#include <switchyard/model/added_disturbance.hpp>
#include <switchyard/model/error_hull.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

namespace switchyard::model {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double round_up(double x) { return std::nextafter(x, kInf); }

// A box zonotope enclosing the interval vector (outward).
Zonotope box_zonotope(const IntervalVector& w) {
  const Eigen::Index p = w.size();
  Eigen::VectorXd c(p);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(p, p);
  for (Eigen::Index i = 0; i < p; ++i) {
    c(i) = mid(w(i));
    double r;
    {
      RoundUpward up;
      r = std::max(w(i).upper() - c(i), c(i) - w(i).lower());
    }
    G(i, i) = round_up(r);
  }
  return Zonotope(c, G);
}

Zonotope block_diagonal(const Zonotope& a, const Zonotope& b) {
  Eigen::VectorXd c(a.dim() + b.dim());
  c << a.center(), b.center();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(a.dim() + b.dim(), a.generators().cols() + b.generators().cols());
  G.topLeftCorner(a.dim(), a.generators().cols()) = a.generators();
  G.bottomRightCorner(b.dim(), b.generators().cols()) = b.generators();
  return Zonotope(c, G);
}

IntervalVector inflate(const IntervalVector& x, double eta) {
  IntervalVector y(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double rad = 0.5 * (x(i).upper() - x(i).lower());
    const double pad = eta * rad + 1e-9;
    y(i) = Interval(std::nextafter(x(i).lower() - pad, -kInf), round_up(x(i).upper() + pad));
  }
  return y;
}

IntervalVector hull_of(const IntervalVector& a, const IntervalVector& b) {
  IntervalVector h(a.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) h(i) = hull(a(i), b(i));
  return h;
}

double max_abs(const IntervalVector& x) {
  double r = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) r = std::max({r, std::abs(x(i).lower()), std::abs(x(i).upper())});
  return r;
}

// Per piece [ends[q-1], ends[q]), the hull of the error hulls of every segment touching it;
// with `pads`, segment s is widened by ±pads[s] (the added disturbance's part, superposed).
std::vector<std::optional<IntervalVector>> piece_hulls(const reach::SetpointMode& mode, const reach::ModeTube& tube,
                                                       const std::vector<double>& ends,
                                                       const std::vector<Eigen::VectorXd>* pads = nullptr) {
  std::vector<std::optional<IntervalVector>> out(ends.size());
  for (std::size_t s = 0; s + 1 < tube.size(); ++s) {
    const double t0 = tube.times[s];
    const double t1 = tube.times[s + 1];
    IntervalVector h = error_hull(mode, tube, s);
    if (pads)
      for (Eigen::Index i = 0; i < h.size(); ++i) h(i) = h(i) + Interval(-(*pads)[s](i), (*pads)[s](i));
    double start = 0.0;
    for (std::size_t q = 0; q < ends.size(); ++q) {
      if (t0 <= ends[q] && t1 >= start) out[q] = out[q] ? hull_of(*out[q], h) : h;
      start = ends[q];
    }
  }
  return out;
}

// Pieces the tube never reached take the last reached piece's hull (they are beyond
// verified_until; the mode still needs a bound there).
void fill_unvisited(std::vector<std::optional<IntervalVector>>& h) {
  std::optional<IntervalVector> last;
  for (auto& x : h) {
    if (x) last = x;
    else if (last) x = last;
  }
  if (!h.front()) throw std::logic_error("bound_remainder: the tube has no segment");
}

std::string coord_label(const reach::SetpointMode& mode, Eigen::Index i) {
  const Eigen::Index c = mode.tracked[static_cast<std::size_t>(i)];
  if (static_cast<std::size_t>(c) < mode.state_names.size()) return mode.state_names[static_cast<std::size_t>(c)];
  return fmt::format("x[{}]", c);
}

std::string piece_label(const std::vector<double>& ends, std::size_t q) {
  return fmt::format("[{:.4g}, {:.4g}) s", q == 0 ? 0.0 : ends[q - 1], ends[q]);
}

std::string interval_text(const Interval& x) { return fmt::format("[{:.4g}, {:.4g}]", x.lower(), x.upper()); }

void check_inputs(const reach::SetpointMode& base, const std::vector<Eigen::Index>& rows, const FixedPointOptions& o) {
  reach::validate(base);
  const auto k = static_cast<Eigen::Index>(base.tracked.size());
  std::vector<bool> seen(static_cast<std::size_t>(k), false);
  for (Eigen::Index r : rows) {
    if (r < 0 || r >= k) throw std::invalid_argument(fmt::format("bound_remainder: row {} is not a position in tracked [0, {})", r, k));
    if (seen[static_cast<std::size_t>(r)]) throw std::invalid_argument(fmt::format("bound_remainder: row {} appears twice", r));
    seen[static_cast<std::size_t>(r)] = true;
  }
  double last = 0.0;
  for (double e : o.piece_ends) {
    if (!std::isfinite(e) || !(e > last))
      throw std::invalid_argument(fmt::format("bound_remainder: expected finite piece ends > 0 in increasing order, found {} after {}", e, last));
    last = e;
  }
  if (!(o.inflation > 0.0) || !std::isfinite(o.inflation))
    throw std::invalid_argument(fmt::format("bound_remainder: expected an inflation > 0, found {}", o.inflation));
  if (o.max_iterations < 1) throw std::invalid_argument("bound_remainder: expected max_iterations >= 1");
  if (!(o.divergence_limit > 0.0)) throw std::invalid_argument("bound_remainder: expected divergence_limit > 0");
  if (o.inter_sample_substeps < 1) throw std::invalid_argument("bound_remainder: expected inter_sample_substeps >= 1");
}

// Unit columns on `rows` (positions in tracked): how the remainder enters ė.
Eigen::MatrixXd unit_columns(Eigen::Index k, const std::vector<Eigen::Index>& rows) {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(k, static_cast<Eigen::Index>(rows.size()));
  for (std::size_t c = 0; c < rows.size(); ++c) G(rows[c], static_cast<Eigen::Index>(c)) = 1.0;
  return G;
}

// Per piece, the largest |g| of each row, rounded up.
std::vector<Eigen::VectorXd> magnitudes(const std::vector<IntervalVector>& w) {
  std::vector<Eigen::VectorXd> out;
  for (const auto& x : w) {
    Eigen::VectorXd a(x.size());
    for (Eigen::Index c = 0; c < x.size(); ++c) a(c) = round_up(std::max(std::abs(x(c).lower()), std::abs(x(c).upper())));
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace

reach::SetpointMode with_extra_disturbance(const reach::SetpointMode& base, const std::vector<Eigen::Index>& rows,
                                           const std::vector<double>& ends, const std::vector<IntervalVector>& extra) {
  if (ends.empty() || ends.back() != kInf || extra.size() != ends.size())
    throw std::invalid_argument("with_extra_disturbance: expected one interval vector per piece, the last piece to +infinity");
  const auto k = static_cast<Eigen::Index>(base.tracked.size());
  const Eigen::Index p0 = base.dynamics.B.cols();
  const auto p1 = static_cast<Eigen::Index>(rows.size());
  reach::SetpointMode m = base;
  m.dynamics.B = Eigen::MatrixXd::Zero(k, p0 + p1);
  m.dynamics.B.leftCols(p0) = base.dynamics.B;
  for (Eigen::Index c = 0; c < p1; ++c) m.dynamics.B(rows[static_cast<std::size_t>(c)], p0 + c) = 1.0;
  std::vector<reach::DisturbancePiece> own = base.dynamics.disturbance;
  if (own.empty() && p0 == 0) {  // no disturbance of its own: the extra pieces alone
    m.dynamics.disturbance.clear();
    for (std::size_t q = 0; q < ends.size(); ++q) {
      if (extra[q].size() != p1) throw std::invalid_argument("with_extra_disturbance: expected one interval per row");
      m.dynamics.disturbance.push_back({ends[q], box_zonotope(extra[q])});
    }
    return m;
  }
  if (own.empty()) own.push_back({kInf, Zonotope(Eigen::VectorXd::Zero(p0), Eigen::MatrixXd::Zero(p0, 0))});  // w ≡ 0
  std::vector<double> merged;
  for (const auto& pc : own) merged.push_back(pc.until);
  merged.insert(merged.end(), ends.begin(), ends.end());
  std::sort(merged.begin(), merged.end());
  merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
  m.dynamics.disturbance.clear();
  std::size_t a = 0, b = 0;
  for (double t : merged) {
    while (own[a].until < t) ++a;  // the piece of `own` that covers (previous, t]
    while (ends[b] < t) ++b;
    if (extra[b].size() != p1) throw std::invalid_argument("with_extra_disturbance: expected one interval per row");
    m.dynamics.disturbance.push_back({t, block_diagonal(own[a].set, box_zonotope(extra[b]))});
  }
  return m;
}

RemainderBound bound_remainder(const reach::SetpointMode& base, const std::vector<Eigen::Index>& rows,
                               const RemainderFunction& remainder, const FixedPointOptions& options) {
  check_inputs(base, rows, options);
  RemainderBound out{base, false, 0, {}, {}, {}, {}, 0.0, {}};
  out.rows = rows;
  out.piece_ends = options.piece_ends;
  out.piece_ends.push_back(kInf);
  const std::vector<double>& ends = out.piece_ends;
  const std::size_t P = ends.size();
  reach::TubeOptions topt = options.tube;
  topt.stop_when_converged = false;

  const reach::ModeTube base_tube = reach::mode_tube(base, topt);
  auto hulls = piece_hulls(base, base_tube, ends);
  fill_unvisited(hulls);
  const bool superposed = options.verification == FixedPointOptions::Verification::Superposed;
  std::optional<AddedDisturbance> added;
  if (superposed)
    added.emplace(base_tube, base.dynamics.A, unit_columns(static_cast<Eigen::Index>(base.tracked.size()), rows),
                  options.inter_sample_substeps);
  std::vector<IntervalVector> omega(P);
  for (std::size_t q = 0; q < P; ++q) omega[q] = inflate(*hulls[q], options.inflation);

  std::string why;
  for (int it = 1; it <= options.max_iterations; ++it) {
    out.iterations = it;
    out.regions = omega;
    out.remainders.assign(P, IntervalVector());
    for (std::size_t q = 0; q < P; ++q) {
      out.remainders[q] = remainder(omega[q]);
      if (out.remainders[q].size() != static_cast<Eigen::Index>(rows.size()))
        throw std::invalid_argument(fmt::format("bound_remainder: the remainder function returned {} intervals, expected {}",
                                                out.remainders[q].size(), rows.size()));
    }
    double wmax = 0;
    std::size_t mq = 0;
    Eigen::Index mc = 0;
    for (std::size_t q = 0; q < P; ++q)
      for (Eigen::Index c = 0; c < out.remainders[q].size(); ++c) {
        const double v = std::max(std::abs(out.remainders[q](c).lower()), std::abs(out.remainders[q](c).upper()));
        if (!(v <= wmax)) wmax = v, mq = q, mc = c;
      }
    if (!std::isfinite(wmax) || wmax > options.divergence_limit) {
      why = fmt::format("at iteration {} the remainder of the row of {} on the piece {} reached {:.3g}: the regions grew too large "
                        "for the linearisation{}{}",
                        it, coord_label(base, rows[static_cast<std::size_t>(mc)]), piece_label(ends, mq), wmax,
                        why.empty() ? "" : "; before that, ", why);
      break;
    }
    out.mode = with_extra_disturbance(base, rows, ends, out.remainders);
    std::vector<std::optional<IntervalVector>> next;
    if (superposed) {
      const std::vector<Eigen::VectorXd> pads = added->segment_radii(ends, magnitudes(out.remainders));
      out.verified_until = base_tube.times.back();
      next = piece_hulls(base, base_tube, ends, &pads);
    } else {
      const reach::ModeTube tube = reach::mode_tube(out.mode, topt);
      out.verified_until = tube.times.empty() ? 0.0 : tube.times.back();
      next = piece_hulls(out.mode, tube, ends);
    }
    // The worst violation: piece, coordinate and by how much the hull left its region.
    bool inside = true;
    double worst = -kInf, biggest = 0;
    std::size_t wq = 0;
    Eigen::Index wi = 0;
    for (std::size_t q = 0; q < P; ++q) {
      if (!next[q]) continue;  // not visited: nothing to verify
      biggest = std::max(biggest, max_abs(*next[q]));
      for (Eigen::Index i = 0; i < next[q]->size(); ++i) {
        const Interval& h = (*next[q])(i);
        const Interval& o = omega[q](i);
        if (h.lower() > o.lower() && h.upper() < o.upper()) continue;
        inside = false;
        const double excess = std::max(o.lower() - h.lower(), h.upper() - o.upper()) / std::max(width(o), 1e-300);
        if (excess > worst) worst = excess, wq = q, wi = i;
      }
    }
    if (inside) {
      out.proven = true;
      break;
    }
    why = fmt::format("at iteration {} the error {} on the piece {} left its region {} (tube hull {})", it,
                      coord_label(base, wi), piece_label(ends, wq), interval_text(omega[wq](wi)),
                      interval_text((*next[wq])(wi)));
    if (!std::isfinite(biggest) || biggest > options.divergence_limit) {
      why += fmt::format("; the iteration diverged (an error bound reached {:.3g})", biggest);
      break;
    }
    fill_unvisited(next);
    for (std::size_t q = 0; q < P; ++q) omega[q] = hull_of(omega[q], inflate(*next[q], options.inflation));
  }
  double wmax = 0;
  for (const auto& w : out.remainders) wmax = std::max(wmax, max_abs(w));
  if (out.proven) {
    out.report = fmt::format(
        "remainder fixed point after {} iteration(s): the tube with the {} disturbance piece(s) stays strictly inside "
        "the regions they were computed on, over [0, {:.4g}] s; largest |remainder| {:.4g}",
        out.iterations, P, out.verified_until, wmax);
  } else {
    out.report = fmt::format("NO remainder fixed point after {} iteration(s), the bound is not proven: {}", out.iterations, why);
  }
  return out;
}

}  // namespace switchyard::model
