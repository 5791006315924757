// Zonotope ⊆ Zonotope, Box ⊆ Zonotope and point ∈ Zonotope.
//
// Exact path (outer has few facets): X ⊆ Y iff h_X(a) <= h_Y(a) for every facet normal a of Y.
// Each normal is enclosed with outward rounding ([lo, hi] contains an exact normal a*), and
// h_X, h_Y are evaluated in interval arithmetic over [lo, hi], so sup h_X <= inf h_Y proves
// the inequality at a*. Non-containment needs only one direction with inf h_X > sup h_Y.
//
// LP path (many facets): the Sadraddini-Tedrake program, solved by Clp, then verified: the LP's
// Gamma, beta leave residuals e = (G_x - G_y Gamma) xi + (c_x - c_y - G_y beta) with
// ||e||_inf <= E, absorbed by a certified basis B of G_y (||B^{-1}||_inf <= kappa), so every
// point of X is c_y + G_y zeta with |zeta_i| <= |Gamma_i| 1 + |beta_i| + [i in B] kappa E.

#include <switchyard/sets/containment.hpp>
#include <switchyard/sets/conversions.hpp>
#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/interval_hull.hpp>
#include <switchyard/sets/support.hpp>

#include "check.hpp"
#include "containment_detail.hpp"
#include "facets_detail.hpp"
#include "lp_detail.hpp"
#include "verified.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <random>

namespace switchyard {

namespace {

ContainmentResult make(Verdict v, bool exact, const char* method) {
  ContainmentResult r;
  r.verdict = v;
  r.exact = exact;
  r.method = method;
  return r;
}

// Enclosures of a . c and sum_j |a . g_j| for all a in [lo, hi]. Inside RoundUpward.
struct SupportParts {
  UpwardInterval ac;
  UpwardInterval s;
};
SupportParts support_parts(const Zonotope& z, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const Eigen::Index n = z.dim();
  SupportParts p{UpwardInterval(0.0), UpwardInterval(0.0)};
  for (Eigen::Index i = 0; i < n; ++i) p.ac += UpwardInterval(lo(i), hi(i)) * UpwardInterval(z.center()(i));
  for (Eigen::Index j = 0; j < z.num_generators(); ++j) {
    UpwardInterval d(0.0);
    for (Eigen::Index i = 0; i < n; ++i) d += UpwardInterval(lo(i), hi(i)) * UpwardInterval(z.generators()(i, j));
    p.s += boost::numeric::abs(d);
  }
  return p;
}

Zonotope without_zero_generators(const Zonotope& z, const std::vector<Eigen::Index>& nz) {
  Eigen::MatrixXd g(z.dim(), static_cast<Eigen::Index>(nz.size()));
  for (std::size_t k = 0; k < nz.size(); ++k) g.col(static_cast<Eigen::Index>(k)) = z.generators().col(nz[k]);
  return Zonotope(z.center(), std::move(g));
}

// Proven inner ⊄ outer in direction d (any double vector).
bool separates(const Zonotope& outer, const Zonotope& inner, const Eigen::VectorXd& d) {
  if (!d.allFinite() || d.isZero(0)) return false;
  return support_lower(inner, d) > support_upper(outer, d);
}

// Verifies an LP solution as described at the top of the file. outer has no zero generators.
bool verify_st(const Zonotope& outer, const Zonotope& inner, const detail::StLp& lp, const detail::Basis& basis) {
  const Eigen::Index n = outer.dim(), my = outer.num_generators(), mx = inner.num_generators();
  if (!lp.Gamma.allFinite() || !lp.beta.allFinite()) return false;
  std::vector<bool> in_basis(static_cast<std::size_t>(my), false);
  for (Eigen::Index j : basis.cols) in_basis[static_cast<std::size_t>(j)] = true;
  double worst = 0;
  {
    RoundUpward up;
    double E = 0;
    for (Eigen::Index r = 0; r < n; ++r) {
      double row = 0;
      for (Eigen::Index j = 0; j < mx; ++j) {
        UpwardInterval e(inner.generators()(r, j));
        for (Eigen::Index i = 0; i < my; ++i) e -= UpwardInterval(outer.generators()(r, i)) * UpwardInterval(lp.Gamma(i, j));
        row += std::max(-e.lower(), e.upper());
      }
      UpwardInterval e0 = UpwardInterval(inner.center()(r)) - UpwardInterval(outer.center()(r));
      for (Eigen::Index i = 0; i < my; ++i) e0 -= UpwardInterval(outer.generators()(r, i)) * UpwardInterval(lp.beta(i));
      row += std::max(-e0.lower(), e0.upper());
      E = std::max(E, row);
    }
    const double absorbed = basis.inverse_norm * E;
    for (Eigen::Index i = 0; i < my; ++i) {
      double s = std::abs(lp.beta(i));
      for (Eigen::Index j = 0; j < mx; ++j) s += std::abs(lp.Gamma(i, j));
      if (in_basis[static_cast<std::size_t>(i)]) s += absorbed;
      worst = std::max(worst, s);
    }
    opaque(worst);
  }
  return worst <= 1;
}

// Directions that often separate: the LP dual, the axes, and normals of a few (n-1)-subsets of
// the outer generators. At most 64 axes, and the sampled normals (an n x (n-1) QR each) only
// while n <= 100, so the search costs O(n (m_outer + m_inner)) per direction and stays
// bounded for large n.
std::optional<Eigen::VectorXd> find_separating(const Zonotope& outer, const Zonotope& inner,
                                               const std::optional<Eigen::VectorXd>& dual) {
  const Eigen::Index n = outer.dim();
  std::vector<Eigen::VectorXd> dirs;
  if (dual) dirs.push_back(*dual);
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(n, 64); ++i) dirs.push_back(Eigen::VectorXd::Unit(n, i));
  dirs.push_back(inner.center() - outer.center());
  for (const auto& d : dirs)
    for (double s : {1.0, -1.0})
      if (separates(outer, inner, s * d)) return Eigen::VectorXd(s * d);
  if (n >= 2 && n <= 100 && outer.num_generators() >= n - 1) {
    std::mt19937_64 rng(12345);
    std::vector<Eigen::Index> idx(static_cast<std::size_t>(outer.num_generators()));
    for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = static_cast<Eigen::Index>(k);
    Eigen::MatrixXd S(n, n - 1);
    for (int trial = 0; trial < 64; ++trial) {
      std::shuffle(idx.begin(), idx.end(), rng);
      for (Eigen::Index k = 0; k < n - 1; ++k) S.col(k) = outer.generators().col(idx[static_cast<std::size_t>(k)]);
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(S);
      const Eigen::VectorXd a = Eigen::MatrixXd(qr.householderQ()).col(n - 1);
      for (double s : {1.0, -1.0})
        if (separates(outer, inner, s * a)) return Eigen::VectorXd(s * a);
    }
  }
  return std::nullopt;
}

}  // namespace

namespace detail {

ZonotopeTest zonotope_contains(const Zonotope& outer_in, const Zonotope& inner, const ContainmentOptions& options) {
  require_same_dim(outer_in.dim(), inner.dim(), "contains(Zonotope, Zonotope)");
  const Eigen::Index n = inner.dim();
  const Zonotope outer = without_zero_generators(outer_in, nonzero_generators(outer_in));
  const std::optional<Basis> basis = certified_basis(outer.generators());
  const bool point = inner.num_generators() == 0 || nonzero_generators(inner).empty();

  long uncertain = 0;
  bool tried_facets = false;
  if (basis && facet_count_bound(outer.num_generators(), n) <= options.max_facets &&
      facet_work(facet_count_bound(outer.num_generators(), n), n, outer.num_generators() + inner.num_generators()) <=
          limits::kMaxFacetWork) {
    tried_facets = true;
    const FacetNormals f = facet_normals(outer);
    uncertain = f.uncertain;
    bool all_ok = true;
    std::ptrdiff_t bad = -1;
    double bad_sign = 1;
    {
      RoundUpward up;
      for (std::size_t k = 0; k < f.normals.size() && bad < 0; ++k) {
        const FacetNormal& fn = f.normals[k];
        const SupportParts po = support_parts(outer, fn.lo, fn.hi);
        const SupportParts pi = support_parts(inner, fn.lo, fn.hi);
        for (double s : {1.0, -1.0}) {
          const UpwardInterval hin = UpwardInterval(s) * pi.ac + pi.s;
          const UpwardInterval hout = UpwardInterval(s) * po.ac + po.s;
          if (hin.upper() <= hout.lower()) continue;
          all_ok = false;
          if (hin.lower() > hout.upper()) {
            bad = static_cast<std::ptrdiff_t>(k);
            bad_sign = s;
            break;
          }
        }
      }
      memory_barrier();
    }
    if (bad >= 0) {
      const Eigen::VectorXd a = bad_sign * f.normals[static_cast<std::size_t>(bad)].a;
      return {make(Verdict::NotContained, true, "facets"), sign_pattern(inner, a)};
    }
    if (all_ok && uncertain == 0) return {make(Verdict::Contained, true, "facets"), {}};
    if (uncertain == 0) return {make(Verdict::Unknown, true, "facets"), {}};
    // Some normals could not be enclosed: the facets may be incomplete; try the LP below.
  }

  // Sadraddini-Tedrake LP (exact for a point inner set: the LP is then point membership).
  const bool exact = point;
  const char* method = tried_facets ? "facets+lp" : "lp";
  std::optional<Eigen::VectorXd> dual;
  if (basis) {
    check_lp_size(n, outer.num_generators(), inner.num_generators(), "contains(Zonotope, Zonotope)");
    const std::optional<StLp> lp = solve_st_lp(outer, inner);
    if (lp) {
      dual = lp->center_dual;
      if (lp->t <= 1 && verify_st(outer, inner, *lp, *basis)) return {make(Verdict::Contained, exact, method), {}};
    }
  }
  if (auto d = find_separating(outer, inner, dual)) return {make(Verdict::NotContained, exact, method), sign_pattern(inner, *d)};
  return {make(Verdict::Unknown, exact && basis.has_value(), method), {}};
}

}  // namespace detail

ContainmentResult contains(const Zonotope& outer, const Zonotope& inner, const ContainmentOptions& options) {
  detail::check_options(options, "contains(Zonotope, Zonotope)");
  return detail::with_witness(detail::zonotope_contains(outer, inner, options), inner);
}

ContainmentResult contains(const Zonotope& outer, const Eigen::Ref<const Eigen::VectorXd>& x, const ContainmentOptions& options) {
  detail::require_same_dim(outer.dim(), x.size(), "contains(Zonotope, point)");
  detail::require_finite(x, "contains(Zonotope, point): point");
  detail::check_options(options, "contains(Zonotope, point)");
  // The center is in every zonotope (β = 0): no facets needed (it is the common question
  // "is w = 0 admissible?" for disturbance sets centred at 0).
  if (x == outer.center()) return ContainmentResult{Verdict::Contained, true, std::nullopt, "center of the zonotope"};
  ContainmentResult r = detail::zonotope_contains(outer, Zonotope(x), options).result;
  if (r.verdict == Verdict::NotContained) r.witness = x;
  return r;
}

ContainmentResult contains(const Zonotope& outer, const Box& inner, const ContainmentOptions& options) {
  detail::require_same_dim(outer.dim(), inner.dim(), "contains(Zonotope, Box)");
  detail::check_options(options, "contains(Zonotope, Box)");
  const Eigen::Index n = inner.dim();
  if (inner.boundary() == Boundary::Open)
    for (Eigen::Index i = 0; i < n; ++i)
      if (inner.lower()(i) == inner.upper()(i)) return make(Verdict::Contained, true, "box-empty");
  if (!inner.is_bounded()) {
    // A free coordinate leaves every bounded set: step past the outer hull in it.
    const Box hull = interval_hull(outer);
    Eigen::VectorXd w(n);
    Eigen::Index free = -1;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = inner.lower()(i), b = inner.upper()(i);
      if (std::isfinite(a) && std::isfinite(b)) {
        w(i) = 0.5 * a + 0.5 * b;
      } else {
        if (free < 0) free = i;
        w(i) = std::isfinite(a) ? std::max(a, hull.upper()(i)) + 1 : (std::isfinite(b) ? std::min(b, hull.lower()(i)) - 1 : hull.upper()(i) + 1);
      }
    }
    ContainmentResult r = make(Verdict::NotContained, true, "box-unbounded");
    r.witness = w;
    return r;
  }
  const Zonotope z = to_zonotope(inner);
  // to_zonotope rounds the radii up; when c ± r is not exactly [l, u], z is a (tiny) superset of
  // the box and only its Contained verdicts carry over.
  bool exact_rep = true;
  {
    Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
    for (Eigen::Index j = 0; j < z.num_generators(); ++j) r += z.generators().col(j).cwiseAbs();
    for (Eigen::Index i = 0; i < n; ++i) {
      double hi_up, hi_dn, lo_up, lo_dn;
      {
        RoundUpward up;
        hi_up = z.center()(i) + r(i);
        lo_up = z.center()(i) - r(i);
        opaque(hi_up), opaque(lo_up);
      }
      {
        RoundDownward dn;
        hi_dn = z.center()(i) + r(i);
        lo_dn = z.center()(i) - r(i);
        opaque(hi_dn), opaque(lo_dn);
      }
      exact_rep = exact_rep && hi_up == inner.upper()(i) && hi_dn == inner.upper()(i) && lo_up == inner.lower()(i) &&
                  lo_dn == inner.lower()(i);
    }
  }
  detail::ZonotopeTest t = detail::zonotope_contains(outer, z, options);
  if (t.result.verdict == Verdict::NotContained) {
    // The sign pattern names a corner of the box; report the exact corner, and when z is not
    // exactly the box, prove that corner outside (the violating point might be in the sliver).
    Eigen::VectorXd corner(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      double dir = 0;
      for (Eigen::Index j = 0; j < z.num_generators(); ++j) dir += z.generators()(i, j) * t.xi(j);
      corner(i) = dir > 0 ? inner.upper()(i) : (dir < 0 ? inner.lower()(i) : z.center()(i));
    }
    if (!exact_rep && detail::zonotope_contains(outer, Zonotope(corner), options).result.verdict != Verdict::NotContained) {
      t.result.verdict = Verdict::Unknown;
      return std::move(t.result);
    }
    t.result.witness = corner;
    return std::move(t.result);
  }
  return detail::with_witness(std::move(t), z);
}

}  // namespace switchyard
