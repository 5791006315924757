// Containment of points, zonotopes and boxes in boxes, H-polytopes, balls and products.
// Zonotope-in-zonotope tests are in zonotope_containment.cpp.

#include <switchyard/sets/containment.hpp>
#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/project.hpp>

#include "check.hpp"
#include "containment_detail.hpp"
#include "kernels.hpp"
#include "vertices_detail.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace switchyard {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ContainmentResult make(Verdict v, bool exact, const char* method) {
  ContainmentResult r;
  r.verdict = v;
  r.exact = exact;
  r.method = method;
  return r;
}

// A small stack buffer for n doubles of scratch; the heap only above 128 dimensions.
class Scratch {
 public:
  explicit Scratch(Eigen::Index n) {
    if (n > kStack) {
      heap_ = std::make_unique<double[]>(static_cast<std::size_t>(n));
      data_ = heap_.get();
    }
  }
  double* data() { return data_; }

 private:
  static constexpr Eigen::Index kStack = 128;
  double stack_[kStack];
  std::unique_ptr<double[]> heap_;
  double* data_ = stack_;
};

// s_i = sum_j |g_ij| in the current rounding mode (any order of the additions gives an upper
// bound under upward rounding and a lower bound under downward rounding).
inline void abs_row_sums(const Eigen::MatrixXd& G, double* s) {
  detail::kernels::abs_row_sums(G.data(), G.rows(), G.cols(), s);
}

// Squared distance enclosure [lo, hi] of a point enclosure v (intervals) to p, inside
// RoundUpward. Returns upper and lower bounds.
struct Range {
  double lo, hi;
};

}  // namespace

namespace detail {

void check_options(const ContainmentOptions& o, const char* what) {
  if (o.max_facets < 0 || o.max_facets > limits::kMaxFacets)
    fail(fmt::format("{}: expected ContainmentOptions::max_facets in [0, {}], got {}", what, limits::kMaxFacets, o.max_facets));
  if (o.max_vertex_log2 < 0 || o.max_vertex_log2 > limits::kMaxVertexLog2)
    fail(fmt::format("{}: expected ContainmentOptions::max_vertex_log2 in [0, {}], got {}", what, limits::kMaxVertexLog2,
                     o.max_vertex_log2));
}

void check_lp_size(Eigen::Index n, Eigen::Index m_outer, Eigen::Index m_inner, const char* what) {
  // Coefficients of the LP (lp.cpp): 2 n per (Gamma_ij, beta_i) pair, 2 per norm-row entry.
  const double nnz = (2.0 * static_cast<double>(n) + 2.0) * static_cast<double>(m_outer) * (static_cast<double>(m_inner) + 1.0) +
                     static_cast<double>(m_outer);
  if (nnz > limits::kMaxLpNonzeros)
    throw SizeLimitError(fmt::format(
        "{}: the containment LP would have about {:.3g} non-zero coefficients (n = {}, {} outer and {} inner generators), "
        "more than the limit {:.3g} (limits::kMaxLpNonzeros); reduce the order of the zonotopes first",
        what, nnz, n, m_outer, m_inner, limits::kMaxLpNonzeros));
}

Eigen::VectorXd sign_pattern(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d) {
  Eigen::VectorXd xi(z.num_generators());
  for (Eigen::Index j = 0; j < z.num_generators(); ++j) xi(j) = z.generators().col(j).dot(d) >= 0 ? 1.0 : -1.0;
  return xi;
}

// --- Zonotope ⊆ Box ---------------------------------------------------------------------------
// inner ⊆ [l, u] iff for every i: c_i + s_i <= u_i and c_i - s_i >= l_i, s_i = sum_j |g_ij|
// (strict for an Open box). The sums and the comparisons are done under upward rounding, so a
// Contained verdict holds in exact arithmetic. Only when that fails do we pay for the lower
// bounds (downward rounding) that prove non-containment.
ZonotopeTest box_contains(const Box& outer, const Zonotope& inner) {
  require_same_dim(outer.dim(), inner.dim(), "contains(Box, Zonotope)");
  const Eigen::Index n = inner.dim();
  const double* c = inner.center().data();
  const double* l = outer.lower().data();
  const double* u = outer.upper().data();
  const bool open = outer.boundary() == Boundary::Open;
  Scratch buf(n);
  double* s = buf.data();
  bool ok = true;
  {
    RoundUpward up;
    abs_row_sums(inner.generators(), s);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double hi = c[i] + s[i];      // >= max_i
      const double neg_lo = s[i] - c[i];  // >= -(min_i)
      const double neg_l = -l[i];
      ok &= open ? (hi < u[i] && neg_lo < neg_l) : (hi <= u[i] && neg_lo <= neg_l);
    }
  }
  if (ok) return {make(Verdict::Contained, true, "box-rows"), {}};
  Eigen::Index bad = -1;
  double side = 0;
  {
    RoundDownward down;
    abs_row_sums(inner.generators(), s);  // now lower bounds of the sums
    for (Eigen::Index i = 0; i < n && bad < 0; ++i) {
      const double max_lo = c[i] + s[i];          // <= max_i
      const double neg_min_lo = s[i] + (-c[i]);   // <= -(min_i)
      const bool above = open ? max_lo >= u[i] : max_lo > u[i];
      const bool below = open ? neg_min_lo >= -l[i] : neg_min_lo > -l[i];
      if (above) {
        bad = i;
        side = 1;
      } else if (below) {
        bad = i;
        side = -1;
      }
    }
  }
  if (bad < 0) return {make(Verdict::Unknown, true, "box-rows"), {}};
  ZonotopeTest t{make(Verdict::NotContained, true, "box-rows"), Eigen::VectorXd(inner.num_generators())};
  for (Eigen::Index j = 0; j < inner.num_generators(); ++j)
    t.xi(j) = side * (inner.generators()(bad, j) >= 0 ? 1.0 : -1.0);
  return t;
}

// --- Zonotope ⊆ HPolytope ---------------------------------------------------------------------
// inner ⊆ {A x <= b} iff h_inner(a_k) <= b_k for every row; bounds of h under upward rounding.
ZonotopeTest hpolytope_contains(const HPolytope& outer, const Zonotope& inner) {
  require_same_dim(outer.dim(), inner.dim(), "contains(HPolytope, Zonotope)");
  const Eigen::Index n = inner.dim();
  const bool open = outer.boundary() == Boundary::Open;
  bool all = true;
  Eigen::Index bad = -1;
  {
    RoundUpward up;
    for (Eigen::Index k = 0; k < outer.num_constraints(); ++k) {
      const double b = outer.b()(k);
      if (b == kInf) continue;
      const Eigen::VectorXd a = outer.A().row(k).transpose();
      const double* ad = a.data();
      double hu = 0, hneg = 0;  // hu >= h, hneg >= -h_lower... accumulated as described below
      {
        double pu = 0, pn = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
          pu += ad[i] * inner.center()(i);
          pn += (-ad[i]) * inner.center()(i);
        }
        hu = pu;    // >= a . c
        hneg = pn;  // >= -(a . c)
      }
      for (Eigen::Index j = 0; j < inner.num_generators(); ++j) {
        const double* g = inner.generators().col(j).data();
        double pu = 0, pn = 0;
        for (Eigen::Index i = 0; i < n; ++i) {
          pu += ad[i] * g[i];
          pn += (-ad[i]) * g[i];
        }
        hu += std::max(pu, pn);                   // |a.g| <= max(pu, pn)
        hneg += std::min(std::min(pu, pn), 0.0);  // -|a.g| <= -max(-pn, -pu, 0)
      }
      const bool row_ok = open ? hu < b : hu <= b;
      if (!row_ok) {
        all = false;
        const double h_lo = -hneg;  // <= h
        const bool row_bad = open ? h_lo >= b : h_lo > b;
        if (row_bad && bad < 0) bad = k;
      }
    }
  }
  if (all) return {make(Verdict::Contained, true, "hpoly-rows"), {}};
  if (bad < 0) return {make(Verdict::Unknown, true, "hpoly-rows"), {}};
  return {make(Verdict::NotContained, true, "hpoly-rows"), sign_pattern(inner, outer.A().row(bad).transpose())};
}

// --- Zonotope ⊆ Ball --------------------------------------------------------------------------
namespace {

// Enclosure of ||c + G xi - p||^2 for an exact sign vector xi, inside RoundUpward.
Range squared_distance(const Zonotope& z, const Eigen::VectorXd& p, const Eigen::VectorXd& xi) {
  UpwardInterval d2(0.0);
  for (Eigen::Index i = 0; i < z.dim(); ++i) {
    UpwardInterval v = UpwardInterval(z.center()(i)) - UpwardInterval(p(i));
    for (Eigen::Index j = 0; j < z.num_generators(); ++j)
      if (xi(j) != 0) v += UpwardInterval(xi(j)) * UpwardInterval(z.generators()(i, j));
    d2 += boost::numeric::square(v);
  }
  return {d2.lower(), d2.upper()};
}

struct BallVerdict {
  bool all_inside = true;
  bool found_outside = false;
  Eigen::VectorXd outside_xi;
};

// Checks the sign vectors produced by `next` (returning false when exhausted).
template <class Next>
BallVerdict check_sign_vectors(const Ball& outer, const Zonotope& inner, Next next) {
  BallVerdict v;
  Eigen::VectorXd xi(inner.num_generators());
  RoundUpward up;
  const UpwardInterval r2 = boost::numeric::square(UpwardInterval(outer.radius()));
  const bool open = outer.boundary() == Boundary::Open;
  while (next(xi)) {
    const Range d = squared_distance(inner, outer.center(), xi);
    const bool inside = open ? d.hi < r2.lower() : d.hi <= r2.lower();
    if (!inside) {
      v.all_inside = false;
      const bool outside = open ? d.lo >= r2.upper() : d.lo > r2.upper();
      if (outside && !v.found_outside) {
        v.found_outside = true;
        v.outside_xi = xi;
      }
    }
  }
  return v;
}

}  // namespace

ZonotopeTest ball_contains(const Ball& outer, const Zonotope& inner, const ContainmentOptions& options) {
  require_same_dim(outer.dim(), inner.dim(), "contains(Ball, Zonotope)");
  const Eigen::Index m = inner.num_generators();
  // ||x - p||^2 is convex, so its maximum over the zonotope is attained at a vertex; every
  // vertex is c + G xi for a sign vector xi.
  // 2-D: the 2 m vertices of the polygon, O(m) work each.
  const double md = static_cast<double>(m);
  if (inner.dim() == 2 && 2 * md * md <= limits::kMaxVertexWork) {
    const GeneratorChain2d chain = generator_chain_2d(inner);
    int k = 0, chain_side = 0;
    auto next = [&](Eigen::VectorXd& xi) {
      if (chain.groups == 0) {
        if (k++ > 0) return false;
        xi.setZero();
        return true;
      }
      if (k == chain.groups) {
        k = 0;
        if (++chain_side == 2) return false;
      }
      xi.setZero();
      const double s = chain_side == 0 ? 1.0 : -1.0;
      for (std::size_t e = 0; e < chain.index.size(); ++e)
        xi(chain.index[e]) = s * chain.flip[e] * (chain.group[e] < k ? 1.0 : -1.0);
      ++k;
      return true;
    };
    const BallVerdict v = check_sign_vectors(outer, inner, next);
    if (v.all_inside) return {make(Verdict::Contained, true, "ball-vertices"), {}};
    if (v.found_outside) return {make(Verdict::NotContained, true, "ball-vertices"), v.outside_xi};
    return {make(Verdict::Unknown, true, "ball-vertices"), {}};
  }
  std::vector<Eigen::Index> nz;
  for (Eigen::Index j = 0; j < m; ++j)
    if (!inner.generators().col(j).isZero(0)) nz.push_back(j);
  const auto nzd = static_cast<double>(nz.size());
  if (static_cast<long>(nz.size()) <= options.max_vertex_log2 &&
      std::ldexp(1.0, static_cast<int>(nz.size())) * static_cast<double>(inner.dim()) * nzd <= limits::kMaxVertexWork) {
    const std::uint64_t count = std::uint64_t{1} << nz.size();
    std::uint64_t s = 0;
    auto next = [&](Eigen::VectorXd& xi) {
      if (s == count) return false;
      xi.setZero();
      for (std::size_t k = 0; k < nz.size(); ++k) xi(nz[k]) = ((s >> k) & 1U) ? 1.0 : -1.0;
      ++s;
      return true;
    };
    const BallVerdict v = check_sign_vectors(outer, inner, next);
    if (v.all_inside) return {make(Verdict::Contained, true, "ball-vertices"), {}};
    if (v.found_outside) return {make(Verdict::NotContained, true, "ball-vertices"), v.outside_xi};
    return {make(Verdict::Unknown, true, "ball-vertices"), {}};
  }
  // Too many vertices: sufficient tests. (1) ||c - p|| + sum_j ||g_j|| <= r (triangle
  // inequality); (2) the interval hull's farthest corner is inside.
  const bool open = outer.boundary() == Boundary::Open;
  {
    RoundUpward up;
    const double r2lo = -((-outer.radius()) * outer.radius());
    double tri = std::sqrt((inner.center() - outer.center()).squaredNorm());
    for (Eigen::Index j = 0; j < m; ++j) tri += std::sqrt(inner.generators().col(j).squaredNorm());
    // tri is an upper bound of the triangle-inequality radius; compare squares conservatively.
    double tri2 = tri * tri;
    opaque(tri2);
    bool ok = open ? tri2 < r2lo : tri2 <= r2lo;
    if (!ok) {
      double far2 = 0;
      for (Eigen::Index i = 0; i < inner.dim(); ++i) {
        double s = 0;
        for (Eigen::Index j = 0; j < m; ++j) s += std::abs(inner.generators()(i, j));
        const double dc = std::max(inner.center()(i) - outer.center()(i), outer.center()(i) - inner.center()(i));
        const double e = dc + s;  // >= max |x_i - p_i| over the hull
        far2 += e * e;
      }
      opaque(far2);
      ok = open ? far2 < r2lo : far2 <= r2lo;
    }
    if (ok) return {make(Verdict::Contained, false, "ball-bound"), {}};
  }
  // Search for a vertex outside: ascend ||x - p|| by xi <- sign(G^T (x - p)) from a few starts.
  // (At most 16 axis starts, so the search costs O(n m) per start and iteration.)
  Eigen::VectorXd best;
  const Eigen::Index starts = std::min<Eigen::Index>(inner.dim(), 16);
  for (Eigen::Index start = 0; start <= starts; ++start) {
    Eigen::VectorXd d = start == 0 ? Eigen::VectorXd(inner.center() - outer.center())
                                   : Eigen::VectorXd(Eigen::VectorXd::Unit(inner.dim(), start - 1));
    if (d.isZero(0)) d = Eigen::VectorXd::Ones(inner.dim());
    Eigen::VectorXd xi = sign_pattern(inner, d);
    for (int it = 0; it < 20; ++it) {
      const Eigen::VectorXd x = inner.center() + inner.generators() * xi;
      Eigen::VectorXd nxi = sign_pattern(inner, x - outer.center());
      if (nxi == xi) break;
      xi = nxi;
    }
    bool found = false;
    auto next = [&, done = false](Eigen::VectorXd& out) mutable {
      if (done) return false;
      out = xi;
      done = true;
      return true;
    };
    const BallVerdict v = check_sign_vectors(outer, inner, next);
    if (v.found_outside) {
      best = v.outside_xi;
      found = true;
    }
    if (found) return {make(Verdict::NotContained, false, "ball-bound"), best};
  }
  return {make(Verdict::Unknown, false, "ball-bound"), {}};
}

}  // namespace detail

// --- public entry points: zonotopes -----------------------------------------------------------

ContainmentResult contains(const Box& outer, const Zonotope& inner) {
  return detail::with_witness(detail::box_contains(outer, inner), inner);
}

ContainmentResult contains(const HPolytope& outer, const Zonotope& inner) {
  return detail::with_witness(detail::hpolytope_contains(outer, inner), inner);
}

ContainmentResult contains(const Ball& outer, const Zonotope& inner, const ContainmentOptions& options) {
  detail::check_options(options, "contains(Ball, Zonotope)");
  return detail::with_witness(detail::ball_contains(outer, inner, options), inner);
}

ContainmentResult contains(const ProductSet& outer, const Zonotope& inner, const ContainmentOptions& options) {
  detail::require_same_dim(outer.dim(), inner.dim(), "contains(ProductSet, Zonotope)");
  detail::check_options(options, "contains(ProductSet, Zonotope)");
  bool exact = true;
  bool unknown = false;
  for (const auto& block : outer.blocks()) {
    const Zonotope part = project(inner, block.coords);
    detail::ZonotopeTest t = std::visit(
        [&](const auto& set) -> detail::ZonotopeTest {
          using T = std::decay_t<decltype(set)>;
          if constexpr (std::is_same_v<T, Box>)
            return detail::box_contains(set, part);
          else if constexpr (std::is_same_v<T, HPolytope>)
            return detail::hpolytope_contains(set, part);
          else if constexpr (std::is_same_v<T, Ball>)
            return detail::ball_contains(set, part, options);
          else
            return detail::zonotope_contains(set, part, options);
        },
        block.set);
    exact = exact && t.result.exact;
    if (t.result.verdict == Verdict::NotContained) {
      // Projection keeps the generator columns, so xi lifts to a point of the full zonotope.
      ContainmentResult r = make(Verdict::NotContained, exact, "product");
      r.method = "product:" + t.result.method;
      r.exact = t.result.exact;
      r.witness = inner.center() + inner.generators() * t.xi;
      return r;
    }
    unknown = unknown || t.result.verdict == Verdict::Unknown;
  }
  return make(unknown ? Verdict::Unknown : Verdict::Contained, exact, "product");
}

// --- points -----------------------------------------------------------------------------------

ContainmentResult contains(const Box& outer, const Eigen::Ref<const Eigen::VectorXd>& x) {
  detail::require_same_dim(outer.dim(), x.size(), "contains(Box, point)");
  detail::require_finite(x, "contains(Box, point): point");
  // Comparisons of doubles are exact: no rounding is involved.
  const bool open = outer.boundary() == Boundary::Open;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const bool in = open ? (outer.lower()(i) < x(i) && x(i) < outer.upper()(i))
                         : (outer.lower()(i) <= x(i) && x(i) <= outer.upper()(i));
    if (!in) {
      ContainmentResult r = make(Verdict::NotContained, true, "point-box");
      r.witness = x;
      return r;
    }
  }
  return make(Verdict::Contained, true, "point-box");
}

ContainmentResult contains(const Ball& outer, const Eigen::Ref<const Eigen::VectorXd>& x) {
  detail::require_same_dim(outer.dim(), x.size(), "contains(Ball, point)");
  detail::require_finite(x, "contains(Ball, point): point");
  const bool open = outer.boundary() == Boundary::Open;
  double d2lo, d2hi, r2lo, r2hi;
  {
    RoundUpward up;
    UpwardInterval d2(0.0);
    for (Eigen::Index i = 0; i < x.size(); ++i)
      d2 += boost::numeric::square(UpwardInterval(x(i)) - UpwardInterval(outer.center()(i)));
    const UpwardInterval r2 = boost::numeric::square(UpwardInterval(outer.radius()));
    d2lo = d2.lower(), d2hi = d2.upper(), r2lo = r2.lower(), r2hi = r2.upper();
    opaque(d2lo), opaque(d2hi), opaque(r2lo), opaque(r2hi);
  }
  Verdict v = Verdict::Unknown;
  if (open ? d2hi < r2lo : d2hi <= r2lo)
    v = Verdict::Contained;
  else if (open ? d2lo >= r2hi : d2lo > r2hi)
    v = Verdict::NotContained;
  ContainmentResult r = make(v, true, "point-ball");
  if (v == Verdict::NotContained) r.witness = x;
  return r;
}

ContainmentResult contains(const HPolytope& outer, const Eigen::Ref<const Eigen::VectorXd>& x) {
  detail::require_same_dim(outer.dim(), x.size(), "contains(HPolytope, point)");
  detail::require_finite(x, "contains(HPolytope, point): point");
  detail::ZonotopeTest t = detail::hpolytope_contains(outer, Zonotope(x));
  ContainmentResult r = std::move(t.result);
  r.method = "point-hpoly";
  if (r.verdict == Verdict::NotContained) r.witness = x;
  return r;
}

ContainmentResult contains(const ProductSet& outer, const Eigen::Ref<const Eigen::VectorXd>& x) {
  detail::require_same_dim(outer.dim(), x.size(), "contains(ProductSet, point)");
  detail::require_finite(x, "contains(ProductSet, point): point");
  return contains(outer, Zonotope(x));
}

// --- boxes ------------------------------------------------------------------------------------

ContainmentResult contains(const Box& outer, const Box& inner) {
  detail::require_same_dim(outer.dim(), inner.dim(), "contains(Box, Box)");
  // An Open box with a zero-width coordinate is empty, hence contained in anything.
  if (inner.boundary() == Boundary::Open)
    for (Eigen::Index i = 0; i < inner.dim(); ++i)
      if (inner.lower()(i) == inner.upper()(i)) return make(Verdict::Contained, true, "box-box");
  // [l', u'] (open or closed) ⊆ [l, u]: l <= l' and u' <= u, strict only when the outer box is
  // open and the inner one closed at that bound.
  const bool strict = outer.boundary() == Boundary::Open && inner.boundary() == Boundary::Closed;
  for (Eigen::Index i = 0; i < inner.dim(); ++i) {
    const double l = outer.lower()(i), u = outer.upper()(i), li = inner.lower()(i), ui = inner.upper()(i);
    const bool lower_ok = strict ? (l < li || l == -kInf) : l <= li;
    const bool upper_ok = strict ? (ui < u || u == kInf) : ui <= u;
    if (!lower_ok || !upper_ok) {
      ContainmentResult r = make(Verdict::NotContained, true, "box-box");
      // A point of inner outside outer: the middle of inner in the other coordinates, and in
      // coordinate i a value of inner beyond the violated bound.
      Eigen::VectorXd w(inner.dim());
      for (Eigen::Index k = 0; k < inner.dim(); ++k) {
        const double a = inner.lower()(k), b = inner.upper()(k);
        w(k) = std::isfinite(a) && std::isfinite(b) ? 0.5 * a + 0.5 * b
               : std::isfinite(a)                   ? a + 1
               : std::isfinite(b)                   ? b - 1
                                                    : 0.0;
      }
      if (inner.boundary() == Boundary::Closed) {
        w(i) = lower_ok ? ui : li;
      } else if (!lower_ok) {  // l > li: a value in (li, min(l, ui))
        const double t = std::min(l, ui);
        w(i) = std::isfinite(li) ? 0.5 * li + 0.5 * t : t - 1;
      } else {  // u < ui: a value in (max(u, li), ui)
        const double t = std::max(u, li);
        w(i) = std::isfinite(ui) ? 0.5 * ui + 0.5 * t : t + 1;
      }
      r.witness = w;
      return r;
    }
  }
  return make(Verdict::Contained, true, "box-box");
}

}  // namespace switchyard
