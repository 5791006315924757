#include <switchyard/reach/invariance.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <switchyard/sets/interval.hpp>

#include "internal.hpp"
#include "tube_support.hpp"

namespace switchyard::reach {

const char* to_string(InvarianceVerdict v) {
  switch (v) {
    case InvarianceVerdict::Proven: return "proven";
    case InvarianceVerdict::ProvenOnPart: return "proven-on-part";
    case InvarianceVerdict::Unknown: return "unknown";
  }
  return "unknown";
}

namespace {

using IntervalVector = std::vector<Interval>;

// {M (r - r0) + offset : r ∈ refs, M ∈ map} as an interval box (k entries). An entry of M that
// is exactly zero contributes nothing, also on an unbounded coordinate of refs (a reference
// coordinate that this part of the tube does not depend on).
IntervalVector reference_part(const Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>& map, const Box& refs,
                              const Eigen::VectorXd& r0, IntervalVector out) {
  const double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < map.rows(); ++i)
    for (Eigen::Index j = 0; j < map.cols(); ++j) {
      const Interval& a = map(i, j);
      if (a.lower() == 0.0 && a.upper() == 0.0) continue;
      if (!std::isfinite(refs.lower()(j)) || !std::isfinite(refs.upper()(j))) {
        out[static_cast<std::size_t>(i)] = Interval(-inf, inf);
        continue;
      }
      out[static_cast<std::size_t>(i)] += a * (Interval(refs.lower()(j), refs.upper()(j)) - Interval(r0(j)));
    }
  return out;
}

using IntervalMatrix = Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>;


// M(t_K) - shift_T = (Φ(t_K) - I) S, since M = E_T + Φ S and S = shift_T - E_T: exactly zero in
// the columns where S is (a set that moves with the setpoint).
IntervalMatrix restart_map(const ModeTube& tube) {
  const auto phi = tube.phi(tube.size() - 1);
  IntervalMatrix out = IntervalMatrix::Constant(tube.k, tube.m, Interval(0.0));
  for (Eigen::Index j = 0; j < tube.m; ++j) {
    if (tube.S.col(j).isZero(0.0)) continue;
    for (Eigen::Index i = 0; i < tube.k; ++i)
      for (Eigen::Index l = 0; l < tube.k; ++l) {
        if (tube.S(l, j) == 0.0) continue;
        Interval p = Interval(phi.mid(i, l)) + Interval(-phi.rad(i, l), phi.rad(i, l));
        if (i == l) p -= Interval(1.0);
        out(i, j) += p * Interval(tube.S(l, j));
      }
  }
  return out;
}

// The coordinates that some block of the set bounds.
std::vector<bool> bounded_coordinates(const ProductSet& set) {
  std::vector<bool> out(static_cast<std::size_t>(set.dim()), false);
  for (const auto& b : set.blocks())
    for (Eigen::Index c : b.coords) out[static_cast<std::size_t>(c)] = true;
  return out;
}

// z ⊕ box on the coordinates that `outer` bounds, embedded in R^n with every other coordinate
// 0 (the outer set leaves those unbounded, so they cannot decide containment); outward: the
// centre moves to the box's middle, the rounding goes into axis generators. Nothing when the
// box is unbounded on a coordinate that `outer` bounds.
std::optional<Zonotope> embed_sum(const Zonotope& z, const IntervalVector& box, const std::vector<Eigen::Index>& tracked,
                                  const ProductSet& outer) {
  const Eigen::Index k = z.dim(), n = outer.dim();
  const std::vector<bool> bounded = bounded_coordinates(outer);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, z.num_generators() + k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const auto row = tracked[static_cast<std::size_t>(i)];
    if (!bounded[static_cast<std::size_t>(row)]) continue;
    const Interval& b = box[static_cast<std::size_t>(i)];
    if (!std::isfinite(b.lower()) || !std::isfinite(b.upper())) return std::nullopt;
    const Interval s = Interval(z.center()(i)) + b;
    const double mid_i = mid(s);
    const Interval dev = s - Interval(mid_i);
    c(row) = mid_i;
    g.row(row).head(z.num_generators()) = z.generators().row(i);
    g(row, z.num_generators() + i) = std::max(-dev.lower(), dev.upper());
  }
  return Zonotope(std::move(c), std::move(g));
}

// One face of X_i over the tracked coordinates: a · x_T <= b (strict: <).
struct Face {
  Eigen::VectorXd a;
  double b = 0.0;
  bool strict = false;
  std::string name;
};

// The bounded faces of X_i's blocks (Box sides, HPolytope rows) over the tracked coordinates;
// nothing when a face involves a free coordinate (validate forbids it; the proof then fails).
std::optional<std::vector<Face>> constraint_faces(const SetpointMode& mode) {
  const auto tp = detail::tracked_position(mode);
  const Eigen::Index k = static_cast<Eigen::Index>(mode.tracked.size());
  std::vector<Face> out;
  bool ok = true;
  const auto add = [&](const std::vector<Eigen::Index>& coords, const Eigen::VectorXd& row, double b, bool strict, std::string name) {
    Face f{Eigen::VectorXd::Zero(k), b, strict, std::move(name)};
    for (std::size_t l = 0; l < coords.size(); ++l) {
      const double v = row(static_cast<Eigen::Index>(l));
      if (v == 0.0) continue;
      const Eigen::Index p = tp[static_cast<std::size_t>(coords[l])];
      if (p < 0) ok = false;
      else f.a(p) = v;
    }
    out.push_back(std::move(f));
  };
  for (const auto& entry : mode.constraints.blocks()) {
    if (const auto* box = std::get_if<Box>(&entry.set)) {
      const bool strict = box->boundary() == Boundary::Open;
      for (Eigen::Index l = 0; l < box->dim(); ++l) {
        const std::vector<Eigen::Index> c{entry.coords[static_cast<std::size_t>(l)]};
        const std::string who = detail::coord_name(mode, c[0]);
        if (std::isfinite(box->upper()(l))) add(c, Eigen::VectorXd::Constant(1, 1.0), box->upper()(l), strict, fmt::format("{} {} {:.6g}", who, strict ? "<" : "<=", box->upper()(l)));
        if (std::isfinite(box->lower()(l))) add(c, Eigen::VectorXd::Constant(1, -1.0), -box->lower()(l), strict, fmt::format("{} {} {:.6g}", who, strict ? ">" : ">=", box->lower()(l)));
      }
    } else if (const auto* poly = std::get_if<HPolytope>(&entry.set)) {
      const bool strict = poly->boundary() == Boundary::Open;
      for (Eigen::Index r = 0; r < poly->num_constraints(); ++r)
        add(entry.coords, poly->A().row(r).transpose(), poly->b()(r), strict, fmt::format("row {} of a polytope", r + 1));
    } else {
      return std::nullopt;
    }
  }
  if (!ok) return std::nullopt;
  return out;
}

// (a) of the header for every r in refs: each face of X_i against the support of the tube in
// its normal, the initial set's balls exact (tube_support.hpp); the failure in words, or nothing.
std::optional<std::string> check_constraints(const ModeTube& tube, const detail::SupportTable& table, const std::vector<Face>& faces,
                                             const Box& refs) {
  for (std::size_t s = 0; s < table.segments(); ++s)
    for (std::size_t fi = 0; fi < faces.size(); ++fi) {
      const Face& f = faces[fi];
      const double h = table.upper(s, fi, refs);
      if (f.strict ? h < f.b : h <= f.b) continue;
      if (!std::isfinite(h)) return fmt::format("X_i: the tube on [{:.6g}, {:.6g}] s is unbounded over the references", tube.times[s], tube.times[s + 1]);
      return fmt::format("X_i: the tube on [{:.6g}, {:.6g}] s is not proven inside X_i ({}: the tube reaches {:.6g} along its normal)",
                         tube.times[s], tube.times[s + 1], f.name, h);
    }
  return std::nullopt;
}

// (b) of the header for every r in refs; the failure in words, or nothing.
std::optional<std::string> check_restart(const SetpointMode& mode, const ModeTube& tube, const Box& refs) {
  // S_i(r) = base + shift r; on the tracked coordinates: base_T + shift_T r0 + shift_T (r - r0).
  Eigen::MatrixXd shift_t(tube.k, tube.m);
  for (Eigen::Index i = 0; i < tube.k; ++i) shift_t.row(i) = mode.initial_shift.row(tube.tracked[static_cast<std::size_t>(i)]);
  IntervalVector minus_origin(static_cast<std::size_t>(tube.k), Interval(0.0));
  for (Eigen::Index i = 0; i < tube.k; ++i)
    for (Eigen::Index j = 0; j < tube.m; ++j)
      if (shift_t(i, j) != 0.0) minus_origin[static_cast<std::size_t>(i)] -= Interval(shift_t(i, j)) * Interval(tube.reference_origin(j));
  const std::size_t last = tube.size() - 1;
  const IntervalVector part = reference_part(restart_map(tube), refs, tube.reference_origin, minus_origin);
  const auto inner = embed_sum(tube.point_set(last), part, tube.tracked, mode.initial_base);
  if (!inner) return std::string("S_i: the tube's set at T, relative to S_i(r), is unbounded over the references");
  const ContainmentResult c = contains(mode.initial_base, *inner);
  if (!c.holds())
    return fmt::format("S_i: the tube's set at T = {:.6g} s is not proven inside S_i(r) ({})", tube.times[last], c.method);
  return std::nullopt;
}

// (c) of the header.
std::optional<std::string> check_disturbance(const SetpointMode& mode, const ModeTube& tube) {
  const auto& pieces = mode.dynamics.disturbance;
  if (pieces.size() < 2) return std::nullopt;
  const double last_start = pieces[pieces.size() - 2].until;
  if (tube.times.back() < last_start)
    return fmt::format("the tube ends at {:.6g} s, before the last disturbance piece starts at {:.6g} s", tube.times.back(), last_start);
  const Zonotope& last = pieces.back().set;
  const auto same = [&](const Zonotope& z) {  // a set contains itself; the test may call the tie unknown
    return z.center() == last.center() && z.generators().cols() == last.generators().cols() && z.generators() == last.generators();
  };
  for (std::size_t p = 0; p + 1 < pieces.size(); ++p)
    if (!same(pieces[p].set) && !contains(pieces[p].set, last).holds())
      return fmt::format("the last disturbance piece is not proven inside piece {} (the restart needs a bound that does not grow)", p + 1);
  return std::nullopt;
}

// outer shrunk by lambda towards r0 (clamped to outer against the rounding).
Box scaled(const Box& outer, const Eigen::VectorXd& r0, double lambda) {
  return Box((r0 + lambda * (outer.lower() - r0)).cwiseMax(outer.lower()), (r0 + lambda * (outer.upper() - r0)).cwiseMin(outer.upper()),
             outer.boundary());
}

}  // namespace

TubeOptions invariance_tube_options(const SetpointMode& mode, TubeOptions options) {
  const auto& pieces = mode.dynamics.disturbance;
  if (pieces.size() >= 2) options.horizon = std::max(options.horizon, pieces[pieces.size() - 2].until + options.horizon);
  return options;
}

InvarianceResult prove_invariance(const SetpointMode& mode, const ModeTube& tube, const InvarianceOptions& options) {
  InvarianceResult out;
  out.restart_time = tube.times.back();
  if (auto why = check_disturbance(mode, tube)) {
    out.reason = *why;
    return out;
  }
  const auto faces = constraint_faces(mode);
  if (!faces) {
    out.reason = "X_i has a block other than Box or HPolytope, or a face on a free coordinate";
    return out;
  }
  std::vector<Eigen::VectorXd> normals;
  for (const Face& f : *faces) normals.push_back(f.a);
  const detail::SupportTable table(tube, detail::exact_initial_set(mode, tube), std::move(normals));
  const auto check_box = [&](const Box& refs) -> std::optional<std::string> {
    if (auto why = check_constraints(tube, table, *faces, refs)) return why;
    return check_restart(mode, tube, refs);
  };
  const auto whole = check_box(mode.references);
  if (!whole) {
    out.verdict = InvarianceVerdict::Proven;
    out.references = mode.references;
    out.reason = fmt::format("the tube stays in X_i up to T = {:.6g} s and is inside S_i(r) at T, for every r in R_i", out.restart_time);
    return out;
  }
  // A smaller box: R_i (capped) shrunk towards the tube's reference origin.
  const double cap = options.unbounded_cap;
  const Box capped(mode.references.lower().cwiseMax(-cap), mode.references.upper().cwiseMin(cap), mode.references.boundary());
  const Eigen::VectorXd& r0 = tube.reference_origin;
  double lo = std::ldexp(1.0, -options.bisections), hi = 1.0;
  if (check_box(scaled(capped, r0, 1.0))) {
    if (auto why = check_box(scaled(capped, r0, lo))) {
      out.reason = *why + fmt::format("; also for the references within {:.3g} of the reference origin", lo);
      return out;
    }
    for (int b = 0; b < options.bisections; ++b) {
      const double m = 0.5 * (lo + hi);
      (check_box(scaled(capped, r0, m)) ? hi : lo) = m;
    }
  } else {
    lo = 1.0;
  }
  // Then each face of that box, in turn (lower then upper, coordinate by coordinate), pushed
  // out towards the capped R_i by bisection: the largest box found, which depends on the order.
  Box best = scaled(capped, r0, lo);
  for (Eigen::Index j = 0; j < best.dim(); ++j)
    for (int side = 0; side < 2; ++side) {
      const double inner = side == 0 ? best.lower()(j) : best.upper()(j);
      const double outer = side == 0 ? capped.lower()(j) : capped.upper()(j);
      const auto with_face = [&](double x) {
        Eigen::VectorXd l = best.lower(), u = best.upper();
        (side == 0 ? l : u)(j) = x;
        return Box(std::move(l), std::move(u), best.boundary());
      };
      if (inner == outer) continue;
      if (!check_box(with_face(outer))) {
        best = with_face(outer);
        continue;
      }
      double good = 0.0, bad = 1.0;  // fractions of the way from inner to outer
      for (int b = 0; b < options.bisections; ++b) {
        const double f = 0.5 * (good + bad);
        (check_box(with_face(inner + f * (outer - inner))) ? bad : good) = f;
      }
      if (good > 0.0) best = with_face(inner + good * (outer - inner));
    }
  out.verdict = InvarianceVerdict::ProvenOnPart;
  out.references = best;
  out.reason = fmt::format(
      "not proven on all of R_i ({}); the largest box found: R_i capped at ±{:g}, shrunk by the factor {:.3g} towards r0, then each "
      "face pushed out in turn by bisection",
      *whole, cap, lo);
  return out;
}

}  // namespace switchyard::reach
