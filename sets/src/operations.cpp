// Minkowski sums, linear and affine maps, translations, Cartesian products, projections,
// interval hulls, support functions and simple conversions.

#include <switchyard/sets/cartesian_product.hpp>
#include <switchyard/sets/conversions.hpp>
#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/interval_hull.hpp>
#include <switchyard/sets/linear_map.hpp>
#include <switchyard/sets/minkowski_sum.hpp>
#include <switchyard/sets/project.hpp>
#include <switchyard/sets/support.hpp>

#include "check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace switchyard {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

Boundary either_open(Boundary a, Boundary b) {
  return (a == Boundary::Open || b == Boundary::Open) ? Boundary::Open : Boundary::Closed;
}

void check_coords(const std::vector<Eigen::Index>& coords, Eigen::Index n, const char* what) {
  if (coords.empty()) detail::fail(fmt::format("{}: expected a non-empty list of coordinates", what));
  for (Eigen::Index c : coords)
    if (c < 0 || c >= n) detail::fail(fmt::format("{}: coordinate {} not in [0, {})", what, c, n));
}
}  // namespace

// --- Minkowski sums ---------------------------------------------------------------------------

Zonotope minkowski_sum(const Zonotope& a, const Zonotope& b) {
  detail::require_same_dim(a.dim(), b.dim(), "minkowski_sum(Zonotope, Zonotope)");
  // Column-major with equal rows: both parts are contiguous runs (a plain copy; Eigen's block
  // assignment handles each 6-double column on its own).
  Eigen::MatrixXd g(a.dim(), a.num_generators() + b.num_generators());
  std::copy_n(a.generators().data(), a.generators().size(), g.data());
  std::copy_n(b.generators().data(), b.generators().size(), g.data() + a.generators().size());
  // The generators are copies of valid ones; only the center's sum can overflow.
  Eigen::VectorXd c = a.center() + b.center();
  detail::require_finite(c, "minkowski_sum(Zonotope, Zonotope): center");
  return Zonotope(std::move(c), std::move(g), detail::Unchecked{});
}

Zonotope minkowski_sum(Zonotope&& a, const Zonotope& b) {
  detail::require_same_dim(a.dim(), b.dim(), "minkowski_sum(Zonotope, Zonotope)");
  const Eigen::Index ma = a.num_generators(), mb = b.num_generators();
  auto [c, g] = std::move(a).take();
  g.conservativeResize(Eigen::NoChange, ma + mb);
  std::copy_n(b.generators().data(), b.generators().size(), g.data() + ma * g.rows());
  c += b.center();
  detail::require_finite(c, "minkowski_sum(Zonotope, Zonotope): center");
  return Zonotope(std::move(c), std::move(g), detail::Unchecked{});
}

Zonotope minkowski_sum(const Zonotope& a, const Box& b) { return minkowski_sum(a, to_zonotope(b)); }

Box minkowski_sum(const Box& a, const Box& b) {
  detail::require_same_dim(a.dim(), b.dim(), "minkowski_sum(Box, Box)");
  Eigen::VectorXd lo(a.dim()), hi(a.dim());
  {
    RoundUpward up;
    hi = a.upper() + b.upper();
    lo = -((-a.lower()) - b.lower());
  }
  return Box(std::move(lo), std::move(hi), either_open(a.boundary(), b.boundary()));
}

// --- linear and affine maps -------------------------------------------------------------------

Zonotope linear_map(const Eigen::Ref<const Eigen::MatrixXd>& M, const Zonotope& z) {
  detail::require_same_dim(z.dim(), M.cols(), "linear_map(M, Zonotope): columns of M vs dim");
  if (M.rows() < 1) detail::fail("linear_map(M, Zonotope): expected M with at least one row (a 0-dimensional image), got 0 rows");
  detail::require_finite(M, "linear_map: M");
  // Column by column with the output in registers (kernels::small_gemm). For the small sizes
  // of reachability loops this beats Eigen's blocked GEMM, which has a setup cost.
  const Eigen::Index k = M.rows(), n = M.cols(), m = z.num_generators();
  Eigen::MatrixXd g(k, m);
  Eigen::VectorXd c(k);
  if (k * n * m > 64 * 64 * 64) {
    g.noalias() = M * z.generators();
    c.noalias() = M * z.center();
    return Zonotope(std::move(c), std::move(g));
  }
  // The kernel wants M contiguous (a Ref may have a larger outer stride). It checks the
  // products for overflow while they are in registers (the constructor's check, fused).
  const bool contiguous = M.outerStride() == k;
  const Eigen::MatrixXd copy = contiguous ? Eigen::MatrixXd() : Eigen::MatrixXd(M);
  const double* mp = contiguous ? M.data() : copy.data();
  const bool finite = detail::kernels::small_gemm(mp, k, n, z.generators().data(), m, g.data()) &&
                      detail::kernels::small_gemm(mp, k, n, z.center().data(), 1, c.data());
  if (!finite) detail::fail("linear_map(M, Zonotope): the result overflows (expected finite entries)");
  return Zonotope(std::move(c), std::move(g), detail::Unchecked{});
}

Zonotope linear_map(const Eigen::Ref<const Eigen::MatrixXd>& M, const Box& b) { return linear_map(M, to_zonotope(b)); }

Zonotope affine_map(const Eigen::Ref<const Eigen::MatrixXd>& M, const Zonotope& z,
                    const Eigen::Ref<const Eigen::VectorXd>& t) {
  detail::require_same_dim(M.rows(), t.size(), "affine_map(M, Zonotope, t): size of t vs rows of M");
  detail::require_finite(t, "affine_map: t");
  Zonotope r = linear_map(M, z);
  return Zonotope(r.center() + t, r.generators());
}

Zonotope translate(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& t) {
  detail::require_same_dim(z.dim(), t.size(), "translate(Zonotope, t)");
  return Zonotope(z.center() + t, z.generators());
}

Box translate(const Box& b, const Eigen::Ref<const Eigen::VectorXd>& t) {
  detail::require_same_dim(b.dim(), t.size(), "translate(Box, t)");
  detail::require_finite(t, "translate(Box, t): t");
  Eigen::VectorXd lo(b.dim()), hi(b.dim());
  {
    RoundUpward up;
    hi = b.upper() + t;
    lo = -((-b.lower()) - t);
  }
  return Box(std::move(lo), std::move(hi), b.boundary());
}

Ball translate(const Ball& b, const Eigen::Ref<const Eigen::VectorXd>& t) {
  detail::require_same_dim(b.dim(), t.size(), "translate(Ball, t)");
  return Ball(b.center() + t, b.radius(), b.boundary());
}

HPolytope translate(const HPolytope& p, const Eigen::Ref<const Eigen::VectorXd>& t) {
  detail::require_same_dim(p.dim(), t.size(), "translate(HPolytope, t)");
  detail::require_finite(t, "translate(HPolytope, t): t");
  // {x : A (x - t) <= b} = {x : A x <= b + A t}; b + A t rounded up contains the exact set.
  Eigen::VectorXd b(p.b().size());
  {
    RoundUpward up;
    for (Eigen::Index k = 0; k < b.size(); ++k) b(k) = p.b()(k) == kInf ? kInf : p.b()(k) + p.A().row(k).dot(t);
  }
  return HPolytope(p.A(), std::move(b), p.boundary());
}

// --- Cartesian products -----------------------------------------------------------------------

Zonotope cartesian_product(const Zonotope& a, const Zonotope& b) {
  const Eigen::Index n = a.dim() + b.dim();
  Eigen::VectorXd c(n);
  c << a.center(), b.center();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, a.num_generators() + b.num_generators());
  g.topLeftCorner(a.dim(), a.num_generators()) = a.generators();
  g.bottomRightCorner(b.dim(), b.num_generators()) = b.generators();
  return Zonotope(std::move(c), std::move(g));
}

Box cartesian_product(const Box& a, const Box& b) {
  if (a.boundary() != b.boundary())
    detail::fail("cartesian_product(Box, Box): expected equal boundaries (both Open or both Closed)");
  Eigen::VectorXd lo(a.dim() + b.dim()), hi(a.dim() + b.dim());
  lo << a.lower(), b.lower();
  hi << a.upper(), b.upper();
  return Box(std::move(lo), std::move(hi), a.boundary());
}

HPolytope cartesian_product(const HPolytope& a, const HPolytope& b) {
  if (a.boundary() != b.boundary())
    detail::fail("cartesian_product(HPolytope, HPolytope): expected equal boundaries");
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(a.num_constraints() + b.num_constraints(), a.dim() + b.dim());
  A.topLeftCorner(a.num_constraints(), a.dim()) = a.A();
  A.bottomRightCorner(b.num_constraints(), b.dim()) = b.A();
  Eigen::VectorXd rhs(a.num_constraints() + b.num_constraints());
  rhs << a.b(), b.b();
  return HPolytope(std::move(A), std::move(rhs), a.boundary());
}

// --- projections ------------------------------------------------------------------------------

Zonotope project(const Zonotope& z, const std::vector<Eigen::Index>& coords) {
  check_coords(coords, z.dim(), "project(Zonotope)");
  return Zonotope(z.center()(coords), z.generators()(coords, Eigen::all));
}

Box project(const Box& b, const std::vector<Eigen::Index>& coords) {
  check_coords(coords, b.dim(), "project(Box)");
  return Box(b.lower()(coords), b.upper()(coords), b.boundary());
}

Ball project(const Ball& b, const std::vector<Eigen::Index>& coords) {
  check_coords(coords, b.dim(), "project(Ball)");
  std::vector<bool> seen(static_cast<std::size_t>(b.dim()), false);
  for (Eigen::Index c : coords) {
    if (seen[static_cast<std::size_t>(c)]) detail::fail("project(Ball): expected distinct coordinates");
    seen[static_cast<std::size_t>(c)] = true;
  }
  return Ball(b.center()(coords), b.radius(), b.boundary());
}

// --- interval hulls ---------------------------------------------------------------------------

Box interval_hull(const Zonotope& z) {
  const Eigen::Index n = z.dim();
  Eigen::VectorXd lo(n), hi(n);
  {
    RoundUpward up;
    // Under upward rounding the accumulated sum bounds sum_j |g_ij| from above.
    detail::kernels::abs_row_sums(z.generators().data(), n, z.num_generators(), hi.data());
    lo = hi - z.center();  // upper bound of s - c, so -lo is a lower bound of c - s
    lo = -lo;
    hi += z.center();
  }
  return Box(std::move(lo), std::move(hi));
}

Box interval_hull(const Ball& b) {
  Eigen::VectorXd lo(b.dim()), hi(b.dim());
  {
    RoundUpward up;
    hi = b.center().array() + b.radius();
    lo = -((-b.center().array()) + b.radius());
  }
  return Box(std::move(lo), std::move(hi), b.boundary());
}

// --- support functions ------------------------------------------------------------------------

double support(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d) {
  detail::require_same_dim(z.dim(), d.size(), "support(Zonotope, d)");
  const double h =
      z.center().dot(d) + detail::kernels::abs_dot_sum(z.generators().data(), z.dim(), z.num_generators(), d.data());
  // A non-finite entry d_i makes the term d_i c_i (and so h) infinite or NaN: a finite h proves
  // d finite, and the check of d costs nothing on the common path.
  if (!std::isfinite(h)) {
    detail::require_finite(d, "support(Zonotope, d): d");
    if (std::isnan(h)) detail::fail("support(Zonotope, d): the value overflows (+inf and -inf terms)");
  }
  return h;
}

namespace {
// Upper bounds of d . x and of -(d . x) for x = column j, under upward rounding.
struct DotBounds {
  double up;      // >= d . x
  double neg_up;  // >= -(d . x)
};
inline DotBounds dot_bounds(const double* d, const double* x, Eigen::Index n) {
  double u = 0, v = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    u += d[i] * x[i];
    v += (-d[i]) * x[i];
  }
  return {u, v};
}
}  // namespace

namespace {
// The position of d's only non-zero entry when d is finite and has exactly one, else −1.
Eigen::Index single_entry(const Eigen::Ref<const Eigen::VectorXd>& d) {
  Eigen::Index p = -1;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (!std::isfinite(d(i))) return -1;
    if (d(i) == 0.0) continue;
    if (p >= 0) return -1;
    p = i;
  }
  return p;
}
}  // namespace

namespace {
// support_upper's sums; the caller has set upward rounding.
double support_upper_sums(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d) {
  const Eigen::Index n = z.dim();
  // A direction with one non-zero entry (the faces of boxes: most supports of a reach
  // analysis): every other product of the general sums below is an exact zero, so the same sums
  // without them, in the kernel's column order (four lanes, ((0 + 1) + (2 + 3)), then the
  // remaining columns one by one), give the same bits in a fraction of the time. (Two non-zero
  // entries would too, but the vector kernel measured faster for them.)
  if (const Eigen::Index p = single_entry(d); p >= 0) {
    const double* G = z.generators().data();
    const Eigen::Index cols = z.num_generators();
    const double dp = d(p);
    auto column = [&](Eigen::Index j) {
      const double gp = G[j * n + p];
      return std::max(dp * gp, (-dp) * gp);
    };
    double t[4] = {};
    Eigen::Index j = 0;
    for (; j + 4 <= cols; j += 4)
      for (int c = 0; c < 4; ++c) t[c] += column(j + c);
    double total = (t[0] + t[1]) + (t[2] + t[3]);
    for (; j < cols; ++j) total += column(j);
    double s = dp * z.center()(p) + total;
    opaque(s);
    return s;
  }
  // |d . g| <= max(up(d . g), up(-d . g)) per column, summed upward (kernels::abs_dot_sum_upper).
  double s = dot_bounds(d.data(), z.center().data(), n).up +
             detail::kernels::abs_dot_sum_upper(z.generators().data(), n, z.num_generators(), d.data());
  opaque(s);  // computed before the caller's guard restores its rounding mode
  // A non-finite d_i makes the center term d_i c_i infinite or NaN, and no finite or +inf term
  // brings the sum back to a finite value: checking d only when s is not finite is exact.
  if (!std::isfinite(s)) detail::require_finite(d, "support_upper(Zonotope, d): d");
  return s;
}
}  // namespace

double support_upper(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d) {
  detail::require_same_dim(z.dim(), d.size(), "support_upper(Zonotope, d)");
  RoundUpward up;
  return support_upper_sums(z, d);
}

double support_upper_unguarded(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d) {
  detail::require_same_dim(z.dim(), d.size(), "support_upper_unguarded(Zonotope, d)");
  return support_upper_sums(z, d);
}

void axis_supports_upper(const Zonotope& z, double* upper, double* lower_neg) {
  const Eigen::Index n = z.dim(), cols = z.num_generators();
  const double* G = z.generators().data();
  RoundUpward up;
  // support_upper's axis sums for all rows at once: lanes by column (j mod 4) over whole blocks
  // of four columns, ((0 + 1) + (2 + 3)), then the remaining columns one by one.
  constexpr Eigen::Index kRows = 16;
  for (Eigen::Index m0 = 0; m0 < n; m0 += kRows) {
    const Eigen::Index rows = std::min(kRows, n - m0);
    double t[kRows][4] = {};
    Eigen::Index j = 0;
    for (; j + 4 <= cols; j += 4)
      for (int c = 0; c < 4; ++c) {
        const double* g = G + (j + c) * n + m0;
        for (Eigen::Index r = 0; r < rows; ++r) t[r][c] += std::abs(g[r]);
      }
    double total[kRows];
    for (Eigen::Index r = 0; r < rows; ++r) total[r] = (t[r][0] + t[r][1]) + (t[r][2] + t[r][3]);
    for (; j < cols; ++j) {
      const double* g = G + j * n + m0;
      for (Eigen::Index r = 0; r < rows; ++r) total[r] += std::abs(g[r]);
    }
    for (Eigen::Index r = 0; r < rows; ++r) {
      const double c = z.center()(m0 + r);
      double hi = c + total[r], lo = (-c) + total[r];
      opaque(hi);
      opaque(lo);
      upper[m0 + r] = hi;
      lower_neg[m0 + r] = lo;
    }
  }
}

double support_lower(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d) {
  detail::require_same_dim(z.dim(), d.size(), "support_lower(Zonotope, d)");
  detail::require_finite(d, "support_lower(Zonotope, d): d");
  const Eigen::Index n = z.dim();
  RoundUpward up;
  // Accumulate an upper bound of -h(d) and negate at the end.
  double neg = dot_bounds(d.data(), z.center().data(), n).neg_up;
  for (Eigen::Index j = 0; j < z.num_generators(); ++j) {
    const DotBounds b = dot_bounds(d.data(), z.generators().col(j).data(), n);
    // |d . g| >= max(-neg_up, -up, 0); add the negation of that lower bound.
    neg += std::min(std::min(b.neg_up, b.up), 0.0);
  }
  opaque(neg);
  return -neg;
}

Eigen::VectorXd support_point(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d) {
  detail::require_same_dim(z.dim(), d.size(), "support_point(Zonotope, d)");
  detail::require_finite(d, "support_point(Zonotope, d): d");
  Eigen::VectorXd x = z.center();
  for (Eigen::Index j = 0; j < z.num_generators(); ++j) {
    if (z.generators().col(j).dot(d) >= 0)
      x += z.generators().col(j);
    else
      x -= z.generators().col(j);
  }
  return x;
}

double support(const Box& b, const Eigen::Ref<const Eigen::VectorXd>& d) {
  detail::require_same_dim(b.dim(), d.size(), "support(Box, d)");
  detail::require_finite(d, "support(Box, d): d");
  double s = 0;
  for (Eigen::Index i = 0; i < b.dim(); ++i) {
    if (d(i) > 0)
      s += d(i) * b.upper()(i);
    else if (d(i) < 0)
      s += d(i) * b.lower()(i);
  }
  return s;
}

double support(const Ball& b, const Eigen::Ref<const Eigen::VectorXd>& d) {
  detail::require_same_dim(b.dim(), d.size(), "support(Ball, d)");
  detail::require_finite(d, "support(Ball, d): d");
  const double h = b.center().dot(d) + b.radius() * d.norm();
  if (std::isnan(h)) detail::fail("support(Ball, d): the value overflows (+inf and -inf terms)");
  return h;
}

// --- conversions ------------------------------------------------------------------------------

Zonotope to_zonotope(const Box& b) {
  if (!b.is_bounded()) detail::fail("to_zonotope(Box): expected a bounded box");
  const Eigen::Index n = b.dim();
  Eigen::VectorXd c(n), r(n);
  Eigen::Index m = 0;
  {
    // Center in nearest rounding, then the half-widths rounded up so that [c - r, c + r]
    // contains [l, u]: r_i >= max(u_i - c_i, c_i - l_i).
    c = 0.5 * b.lower() + 0.5 * b.upper();
    RoundUpward up;
    for (Eigen::Index i = 0; i < n; ++i) {
      r(i) = std::max(b.upper()(i) - c(i), c(i) - b.lower()(i));
      if (r(i) != 0) ++m;
    }
  }
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, m);
  for (Eigen::Index i = 0, j = 0; i < n; ++i)
    if (r(i) != 0) g(i, j++) = r(i);
  return Zonotope(std::move(c), std::move(g));
}

HPolytope halfspaces(const Box& b) {
  const Eigen::Index n = b.dim();
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < n; ++i) m += (b.upper()(i) < kInf) + (b.lower()(i) > -kInf);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd rhs(m);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (b.upper()(i) < kInf) {
      A(k, i) = 1;
      rhs(k++) = b.upper()(i);
    }
    if (b.lower()(i) > -kInf) {
      A(k, i) = -1;
      rhs(k++) = -b.lower()(i);
    }
  }
  return HPolytope(std::move(A), std::move(rhs), b.boundary());
}

}  // namespace switchyard
