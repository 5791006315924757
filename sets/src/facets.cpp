// Facet normals of zonotopes, enclosed with outward rounding; halfspaces(Zonotope).

#include <switchyard/sets/conversions.hpp>
#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/limits.hpp>
#include <switchyard/sets/support.hpp>

#include "check.hpp"
#include "facets_detail.hpp"
#include "orient2d.hpp"
#include "verified.hpp"

#include <Eigen/QR>

#include <climits>
#include <cmath>

namespace switchyard {

namespace detail {

std::vector<Eigen::Index> nonzero_generators(const Zonotope& z) {
  std::vector<Eigen::Index> nz;
  for (Eigen::Index j = 0; j < z.num_generators(); ++j)
    if (!z.generators().col(j).isZero(0)) nz.push_back(j);
  return nz;
}

long facet_count_bound(Eigen::Index m, Eigen::Index n) {
  const Eigen::Index k = n - 1;
  if (k > m) return 0;
  // C(m, k) with saturation.
  long double c = 1;
  for (Eigen::Index i = 1; i <= k; ++i) {
    c = c * static_cast<long double>(m - k + i) / static_cast<long double>(i);
    if (c > static_cast<long double>(LONG_MAX / 4)) return LONG_MAX;
  }
  return 2 * static_cast<long>(std::llround(c));
}

double facet_work(long count, Eigen::Index n, Eigen::Index m_total) {
  const double nd = static_cast<double>(n);
  return 0.5 * static_cast<double>(count) * (nd * nd * nd + nd * static_cast<double>(m_total));
}

namespace {

// Normal of the hyperplane spanned by the columns `sub` of G (n x (n-1)).
std::optional<FacetNormal> subset_normal(const Eigen::MatrixXd& G, const std::vector<Eigen::Index>& sub, long& uncertain) {
  const Eigen::Index n = G.rows();
  FacetNormal f;
  if (n == 1) {
    f.a = f.lo = f.hi = Eigen::VectorXd::Ones(1);
    f.certified = true;
    return f;
  }
  if (n == 2) {
    const Eigen::Vector2d g = G.col(sub[0]);
    f.a = Eigen::Vector2d(-g.y(), g.x());  // exact
    f.lo = f.hi = f.a;
    f.certified = true;
    return f;
  }
  if (n == 3) {
    const Eigen::Vector3d u = G.col(sub[0]), v = G.col(sub[1]);
    f.a = Eigen::Vector3d(cross2(u.y(), u.z(), v.y(), v.z()), cross2(u.z(), u.x(), v.z(), v.x()),
                          cross2(u.x(), u.y(), v.x(), v.y()));
    if (f.a.isZero(0)) return std::nullopt;  // sign-exact: u and v are parallel, no facet
    f.lo.resize(3);
    f.hi.resize(3);
    {
      RoundUpward up;
      const int p[3][2] = {{1, 2}, {2, 0}, {0, 1}};
      for (int i = 0; i < 3; ++i) {
        const UpwardInterval s = UpwardInterval(u(p[i][0])) * UpwardInterval(v(p[i][1])) -
                                 UpwardInterval(u(p[i][1])) * UpwardInterval(v(p[i][0]));
        f.lo(i) = s.lower();
        f.hi(i) = s.upper();
      }
      memory_barrier();
    }
    f.certified = true;
    return f;
  }
  // n >= 4: approximate normal from a full QR, then an enclosure of the exact solution of
  // [G_S^T; e_k^T] a = [0; a_k], whose solution is a normal of the span (if it is a hyperplane).
  Eigen::MatrixXd S(n, n - 1);
  for (Eigen::Index k = 0; k < n - 1; ++k) S.col(k) = G.col(sub[static_cast<std::size_t>(k)]);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(S);
  const Eigen::MatrixXd Q = qr.householderQ();
  f.a = Q.col(n - 1);
  Eigen::Index k;
  f.a.cwiseAbs().maxCoeff(&k);
  Eigen::MatrixXd M(n, n);
  M.topRows(n - 1) = S.transpose();
  M.row(n - 1).setZero();
  M(n - 1, k) = 1;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  rhs(n - 1) = f.a(k);
  const auto e = verified_solve(M, rhs);
  if (!e) {
    ++uncertain;
    return std::nullopt;
  }
  f.lo = e->lo;
  f.hi = e->hi;
  f.certified = true;
  return f;
}

}  // namespace

FacetNormals facet_normals(const Zonotope& z) {
  const Eigen::Index n = z.dim();
  const std::vector<Eigen::Index> nz = nonzero_generators(z);
  const auto m = static_cast<Eigen::Index>(nz.size());
  FacetNormals out;
  const Eigen::Index k = n - 1;
  if (k > m) return out;
  // Enumerate the k-subsets of nz in lexicographic order.
  std::vector<Eigen::Index> pos(static_cast<std::size_t>(k));
  for (Eigen::Index i = 0; i < k; ++i) pos[static_cast<std::size_t>(i)] = i;
  std::vector<Eigen::Index> sub(static_cast<std::size_t>(k));
  while (true) {
    for (Eigen::Index i = 0; i < k; ++i) sub[static_cast<std::size_t>(i)] = nz[static_cast<std::size_t>(pos[static_cast<std::size_t>(i)])];
    if (auto f = subset_normal(z.generators(), sub, out.uncertain)) out.normals.push_back(std::move(*f));
    Eigen::Index i = k - 1;
    while (i >= 0 && pos[static_cast<std::size_t>(i)] == m - k + i) --i;
    if (i < 0) break;
    ++pos[static_cast<std::size_t>(i)];
    for (Eigen::Index j = i + 1; j < k; ++j) pos[static_cast<std::size_t>(j)] = pos[static_cast<std::size_t>(j - 1)] + 1;
  }
  return out;
}

}  // namespace detail

HPolytope halfspaces(const Zonotope& z, long max_facets) {
  if (max_facets < 0 || max_facets > limits::kMaxFacets)
    detail::fail(fmt::format("halfspaces(Zonotope): expected max_facets in [0, {}], got {}", limits::kMaxFacets, max_facets));
  const std::vector<Eigen::Index> nz = detail::nonzero_generators(z);
  const long count = detail::facet_count_bound(static_cast<Eigen::Index>(nz.size()), z.dim());
  if (count > max_facets)
    throw SizeLimitError(
        fmt::format("halfspaces(Zonotope): expected at most {} facets, this zonotope may have {}", max_facets, count));
  if (detail::facet_work(count, z.dim(), static_cast<Eigen::Index>(nz.size())) > limits::kMaxFacetWork)
    throw SizeLimitError(fmt::format(
        "halfspaces(Zonotope): {} facets in dimension {} exceed the work limit limits::kMaxFacetWork = {:.3g} flops", count,
        z.dim(), limits::kMaxFacetWork));
  Eigen::MatrixXd Gnz(z.dim(), static_cast<Eigen::Index>(nz.size()));
  for (std::size_t k = 0; k < nz.size(); ++k) Gnz.col(static_cast<Eigen::Index>(k)) = z.generators().col(nz[k]);
  if (!detail::certified_basis(Gnz))
    detail::fail("halfspaces(Zonotope): expected a full-dimensional zonotope (generators spanning R^n)");
  const detail::FacetNormals f = detail::facet_normals(z);
  const auto rows = static_cast<Eigen::Index>(2 * f.normals.size());
  Eigen::MatrixXd A(rows, z.dim());
  Eigen::VectorXd b(rows);
  Eigen::Index r = 0;
  for (const auto& fn : f.normals) {
    const Eigen::VectorXd a = fn.a / fn.a.lpNorm<Eigen::Infinity>();
    A.row(r) = a.transpose();
    b(r++) = support_upper(z, a);
    A.row(r) = -a.transpose();
    b(r++) = support_upper(z, -a);
  }
  return HPolytope(std::move(A), std::move(b));
}

}  // namespace switchyard
