// X_i kept by an invariant box in error coordinates (box_invariance.hpp).
#include "box_invariance.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <variant>
#include <vector>

#include "internal.hpp"

namespace switchyard::reach::detail {
namespace {

using boost::numeric::lower;
using boost::numeric::upper;

// The interval of c0 + Σ_l coef(l) r_l over the box; nullopt when a used coordinate is unbounded.
std::optional<Interval> affine_over(const Interval& c0, const Eigen::Ref<const Eigen::RowVectorXd>& coef,
                                    const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  Interval s = c0;
  for (Eigen::Index l = 0; l < coef.size(); ++l) {
    if (coef(l) == 0.0) continue;
    if (!std::isfinite(lo(l)) || !std::isfinite(hi(l))) return std::nullopt;
    s += Interval(coef(l)) * Interval(lo(l), hi(l));
  }
  return s;
}

// The bounds of S_i's base and of X_i per tracked coordinate (±inf where a set leaves it free).
struct TrackedBounds {
  std::vector<double> s_lo, s_hi, x_lo, x_hi;
  std::vector<char> x_open;
  bool s_open = true;  ///< every block of S_i over tracked coordinates is an open box
};

std::optional<TrackedBounds> tracked_bounds(const SetpointMode& m) {
  const auto tp = tracked_position(m);
  const std::size_t k = m.tracked.size();
  TrackedBounds b{std::vector<double>(k, -kInf), std::vector<double>(k, kInf), std::vector<double>(k, -kInf),
                  std::vector<double>(k, kInf), std::vector<char>(k, 0)};
  for (const auto& e : m.initial_base.blocks()) {
    const auto* box = std::get_if<Box>(&e.set);
    for (std::size_t l = 0; l < e.coords.size(); ++l) {
      const Eigen::Index p = tp[static_cast<std::size_t>(e.coords[l])];
      if (p < 0) continue;  // free: S_i leaves it unbounded
      if (!box) return std::nullopt;
      b.s_open = b.s_open && box->boundary() == Boundary::Open;
      b.s_lo[static_cast<std::size_t>(p)] = box->lower()(static_cast<Eigen::Index>(l));
      b.s_hi[static_cast<std::size_t>(p)] = box->upper()(static_cast<Eigen::Index>(l));
    }
  }
  for (const auto& e : m.constraints.blocks()) {
    const auto* box = std::get_if<Box>(&e.set);
    if (!box) return std::nullopt;
    for (std::size_t l = 0; l < e.coords.size(); ++l) {
      const Eigen::Index p = tp[static_cast<std::size_t>(e.coords[l])];
      const double lo = box->lower()(static_cast<Eigen::Index>(l)), hi = box->upper()(static_cast<Eigen::Index>(l));
      if (p < 0) {
        if (std::isfinite(lo) || std::isfinite(hi)) return std::nullopt;  // (validate rejects it)
        continue;
      }
      const auto q = static_cast<std::size_t>(p);
      b.x_lo[q] = std::max(b.x_lo[q], lo);
      b.x_hi[q] = std::min(b.x_hi[q], hi);
      b.x_open[q] = b.x_open[q] || box->boundary() == Boundary::Open;
    }
  }
  for (std::size_t q = 0; q < k; ++q)
    if (!std::isfinite(b.s_lo[q]) || !std::isfinite(b.s_hi[q])) return std::nullopt;
  return b;
}

// [min over pieces of the lower end, max of the upper end] of (B w)_a over every piece's set.
std::vector<Interval> disturbance_range(const ErrorDynamics& d) {
  const Eigen::Index k = d.A.rows();
  std::vector<Interval> out(static_cast<std::size_t>(k), Interval(0.0));
  bool first = true;
  for (const auto& piece : d.disturbance) {
    const Eigen::VectorXd& c = piece.set.center();
    const Eigen::MatrixXd& G = piece.set.generators();
    for (Eigen::Index a = 0; a < k; ++a) {
      Interval centre(0.0), radius(0.0);
      for (Eigen::Index p = 0; p < d.B.cols(); ++p) centre += Interval(d.B(a, p)) * Interval(c(p));
      for (Eigen::Index j = 0; j < G.cols(); ++j) {
        Interval g(0.0);
        for (Eigen::Index p = 0; p < d.B.cols(); ++p) g += Interval(d.B(a, p)) * Interval(G(p, j));
        radius += Interval(upper(abs(g)));
      }
      const Interval w(lower(centre - radius), upper(centre + radius));
      auto& o = out[static_cast<std::size_t>(a)];
      o = first ? w : hull(o, w);
    }
    first = false;
  }
  return out;
}

}  // namespace

bool x_kept_by_invariant_box(const SetpointMode& m, const Eigen::VectorXd& r_lo, const Eigen::VectorXd& r_hi) {
  const auto bounds = tracked_bounds(m);
  if (!bounds) return false;
  const std::size_t k = m.tracked.size();
  const Eigen::Index mr = m.reference_dim();
  // Per tracked coordinate, over the reference box: x*(r), S_i(r)'s ends, E(r)'s ends.
  std::vector<Interval> xs(k), s_lo(k), s_hi(k), e_lo(k), e_hi(k);
  for (std::size_t q = 0; q < k; ++q) {
    const Eigen::Index c = m.tracked[q];
    const auto x = affine_over(Interval(m.equilibrium_offset(c)), m.equilibrium_map.row(c), r_lo, r_hi);
    const auto sh = affine_over(Interval(0.0), m.initial_shift.row(c), r_lo, r_hi);
    // e = x − x*(r) over S_i(r): base − offset + (shift − map) r, with the difference formed
    // per coefficient (the two terms move together in r).
    Interval rel(0.0);
    for (Eigen::Index l = 0; l < mr; ++l) {
      const Interval coef = Interval(m.initial_shift(c, l)) - Interval(m.equilibrium_map(c, l));
      if (lower(coef) == 0.0 && upper(coef) == 0.0) continue;
      if (!std::isfinite(r_lo(l)) || !std::isfinite(r_hi(l))) return false;
      rel += coef * Interval(r_lo(l), r_hi(l));
    }
    if (!x || !sh) return false;
    xs[q] = *x;
    s_lo[q] = Interval(bounds->s_lo[q]) + *sh;
    s_hi[q] = Interval(bounds->s_hi[q]) + *sh;
    const Interval elo = Interval(bounds->s_lo[q]) - Interval(m.equilibrium_offset(c)) + rel;
    const Interval ehi = Interval(bounds->s_hi[q]) - Interval(m.equilibrium_offset(c)) + rel;
    e_lo[q] = Interval(std::min(0.0, lower(elo)), std::min(0.0, upper(elo)));
    e_hi[q] = Interval(std::max(0.0, lower(ehi)), std::max(0.0, upper(ehi)));
  }
  // x*(r) + E(r) = hull(S_i(r), x*(r)) inside X_i, E(r) from the closure of S_i(r). When S_i is
  // open, its states lie in the interior of that hull, and so do their trajectories: the flow
  // over [0, t] with any admissible disturbance is an affine homeomorphism that maps the
  // invariant hull into itself, hence its interior into the hull's interior. The open hull then
  // only needs the closure of X_i around it.
  for (std::size_t q = 0; q < k; ++q) {
    const double lo = std::min(lower(xs[q]), lower(s_lo[q])), hi = std::max(upper(xs[q]), upper(s_hi[q]));
    const bool open = bounds->x_open[q] != 0 && !bounds->s_open;
    if (open ? !(lo > bounds->x_lo[q]) : !(lo >= bounds->x_lo[q])) return false;
    if (open ? !(hi < bounds->x_hi[q]) : !(hi <= bounds->x_hi[q])) return false;
  }
  // Nagumo at each face of E(r): on e_a = hi_a, sup (A e + B w)_a <= 0; on e_a = lo_a, inf >= 0.
  const Eigen::MatrixXd& A = m.dynamics.A;
  const std::vector<Interval> w = disturbance_range(m.dynamics);
  for (std::size_t a = 0; a < k; ++a) {
    const auto ia = static_cast<Eigen::Index>(a);
    for (const bool up_face : {true, false}) {
      Interval s = Interval(A(ia, ia)) * (up_face ? e_hi[a] : e_lo[a]) + w[a];
      double bound = up_face ? upper(s) : lower(s);
      for (std::size_t b = 0; b < k && std::isfinite(bound); ++b) {
        if (b == a) continue;
        const Interval coef(A(ia, static_cast<Eigen::Index>(b)));
        const Interval p1 = coef * e_lo[b], p2 = coef * e_hi[b];
        // the worst over the face, in the directed rounding of the bound
        Interval t = up_face ? Interval(bound) + Interval(std::max(upper(p1), upper(p2)))
                             : Interval(bound) + Interval(std::min(lower(p1), lower(p2)));
        bound = up_face ? upper(t) : lower(t);
      }
      if (up_face ? !(bound <= 0.0) : !(bound >= 0.0)) return false;
    }
  }
  return true;
}

}  // namespace switchyard::reach::detail
