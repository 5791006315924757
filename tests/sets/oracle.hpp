#pragma once
// Independent oracles for the randomized tests: brute-force vertex enumeration and facet
// normals by generalized cross products, in long double, with a tie band. They share no code
// with the library's containment tests.

#include <switchyard/sets.hpp>

#include <cmath>
#include <utility>
#include <random>
#include <vector>

namespace oracle {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

enum class Truth { In, Out, Tie };

inline std::vector<VectorXd> vertices(const switchyard::Zonotope& z) {
  const Index m = z.num_generators();
  std::vector<VectorXd> out;
  for (unsigned long s = 0; s < (1UL << m); ++s) {
    VectorXd x = z.center();
    for (Index j = 0; j < m; ++j) x += ((s >> j) & 1UL ? 1.0 : -1.0) * z.generators().col(j);
    out.push_back(x);
  }
  return out;
}

inline long double det(std::vector<std::vector<long double>> a) {
  const std::size_t n = a.size();
  long double d = 1;
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
    if (a[p][c] == 0) return 0;
    if (p != c) std::swap(a[p], a[c]), d = -d;
    d *= a[c][c];
    for (std::size_t r = c + 1; r < n; ++r) {
      const long double f = a[r][c] / a[c][c];
      for (std::size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
    }
  }
  return d;
}

/// Normals of the zonotope's facets: generalized cross products of (n-1)-subsets of generators
/// (cofactor expansion), normalized; degenerate subsets skipped.
inline std::vector<LVec> facet_normals(const switchyard::Zonotope& z) {
  const Index n = z.dim(), m = z.num_generators();
  std::vector<LVec> out;
  if (n == 1) {
    out.push_back(LVec::Ones(1));
    return out;
  }
  std::vector<Index> pos(static_cast<std::size_t>(n - 1));
  for (Index i = 0; i < n - 1; ++i) pos[static_cast<std::size_t>(i)] = i;
  if (n - 1 > m) return out;
  while (true) {
    LVec a(n);
    for (Index i = 0; i < n; ++i) {
      std::vector<std::vector<long double>> minor;
      for (Index r = 0; r < n; ++r) {
        if (r == i) continue;
        std::vector<long double> row;
        for (Index c : pos) row.push_back(static_cast<long double>(z.generators()(r, c)));
        minor.push_back(row);
      }
      a(i) = ((i % 2) ? -1.0L : 1.0L) * det(minor);
    }
    const long double nrm = a.norm();
    if (nrm > 1e-12L) out.push_back(a / nrm);
    Index i = n - 2;
    while (i >= 0 && pos[static_cast<std::size_t>(i)] == m - (n - 1) + i) --i;
    if (i < 0) break;
    ++pos[static_cast<std::size_t>(i)];
    for (Index j = i + 1; j < n - 1; ++j) pos[static_cast<std::size_t>(j)] = pos[static_cast<std::size_t>(j - 1)] + 1;
  }
  return out;
}

inline long double support(const switchyard::Zonotope& z, const LVec& a) {
  long double h = 0;
  for (Index i = 0; i < z.dim(); ++i) h += a(i) * z.center()(i);
  for (Index j = 0; j < z.num_generators(); ++j) {
    long double d = 0;
    for (Index i = 0; i < z.dim(); ++i) d += a(i) * z.generators()(i, j);
    h += std::fabs(d);
  }
  return h;
}

/// Margin of x in the zonotope: max over facets of a.x - h(a) (<= 0 inside). Full-dim only.
struct HRep {
  std::vector<LVec> a;
  std::vector<long double> b;
  long double scale = 1;
  explicit HRep(const switchyard::Zonotope& z) {
    for (const auto& n : facet_normals(z)) {
      a.push_back(n), b.push_back(support(z, n));
      a.push_back(-n), b.push_back(support(z, -n));
    }
    scale = 1 + z.center().cwiseAbs().maxCoeff() + z.generators().cwiseAbs().colwise().sum().maxCoeff();
  }
  /// The facets in double (for batched point checks; tolerance covers the rounding).
  std::pair<MatrixXd, VectorXd> as_double() const {
    MatrixXd A(static_cast<Index>(a.size()), a.empty() ? 0 : a[0].size());
    VectorXd bb(static_cast<Index>(a.size()));
    for (std::size_t k = 0; k < a.size(); ++k) {
      A.row(static_cast<Index>(k)) = a[k].cast<double>().transpose();
      bb(static_cast<Index>(k)) = static_cast<double>(b[k]);
    }
    return {A, bb};
  }
  long double margin(const VectorXd& x) const {
    long double worst = -1e300L;
    for (std::size_t k = 0; k < a.size(); ++k) {
      long double s = -b[k];
      for (Index i = 0; i < x.size(); ++i) s += a[k](i) * x(i);
      worst = std::max(worst, s);
    }
    return worst;
  }
  /// Exact truth of inner ⊆ this, by inner's vertices against the facets.
  Truth contains(const switchyard::Zonotope& inner, long double tol) const {
    long double worst = -1e300L;
    for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, support(inner, a[k]) - b[k]);
    if (worst > tol * scale) return Truth::Out;
    if (worst < -tol * scale) return Truth::In;
    return Truth::Tie;
  }
};

inline MatrixXd random_matrix(std::mt19937_64& rng, Index r, Index c) {
  std::uniform_real_distribution<double> u(-1, 1);
  MatrixXd m(r, c);
  for (Index i = 0; i < r; ++i)
    for (Index j = 0; j < c; ++j) m(i, j) = u(rng);
  return m;
}

inline VectorXd random_point(std::mt19937_64& rng, const switchyard::Zonotope& z) {
  std::uniform_real_distribution<double> u(-1, 1);
  VectorXd x = z.center();
  for (Index j = 0; j < z.num_generators(); ++j) x += u(rng) * z.generators().col(j);
  return x;
}

}  // namespace oracle
