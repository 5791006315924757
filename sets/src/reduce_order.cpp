#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/reduce_order.hpp>

#include "check.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace switchyard {

namespace {

// Indices of the `keep` generators with the largest score, in increasing column order.
// Scratch buffers are thread_local so that reduction in a loop does not allocate them anew.
const std::vector<Eigen::Index>& top_generators(const Eigen::MatrixXd& G, Eigen::Index keep, ReductionMethod method) {
  thread_local std::vector<double> score;
  thread_local std::vector<Eigen::Index> idx;
  const auto m = static_cast<std::size_t>(G.cols());
  score.resize(m);
  idx.resize(m);
  const Eigen::Index n = G.rows();
  for (Eigen::Index j = 0; j < G.cols(); ++j) {
    const double* g = G.data() + j * n;
    double one = 0, inf = 0, two = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = std::abs(g[i]);
      one += a;
      inf = std::max(inf, a);
      two += a * a;
    }
    score[static_cast<std::size_t>(j)] = method == ReductionMethod::Combastel ? two : one - inf;
    idx[static_cast<std::size_t>(j)] = j;
  }
  const auto k = static_cast<std::ptrdiff_t>(keep);
  // Larger score first; ties by column so that the result does not depend on the library.
  auto greater = [&](Eigen::Index a, Eigen::Index b) {
    const double sa = score[static_cast<std::size_t>(a)], sb = score[static_cast<std::size_t>(b)];
    return sa > sb || (sa == sb && a < b);
  };
  if (k > 0 && k < static_cast<std::ptrdiff_t>(m)) std::nth_element(idx.begin(), idx.begin() + k, idx.end(), greater);
  std::sort(idx.begin(), idx.begin() + k);
  std::sort(idx.begin() + k, idx.end());
  return idx;
}

}  // namespace

Zonotope reduce_order(const Zonotope& z, double order, ReductionMethod method) {
  if (!(order >= 1)) detail::fail(fmt::format("reduce_order: expected order >= 1, got {}", order));
  const Eigen::Index n = z.dim(), m = z.num_generators();
  const double cap = std::floor(order * static_cast<double>(n));
  if (static_cast<double>(m) <= cap) return z;
  const auto max_gens = static_cast<Eigen::Index>(cap);
  const Eigen::Index keep = max_gens - n;  // n generators are left for the enclosing box
  const Eigen::MatrixXd& G = z.generators();
  const std::vector<Eigen::Index>& idx = top_generators(G, keep, method);
  const auto removed_begin = idx.begin() + static_cast<std::ptrdiff_t>(keep);

  if (method == ReductionMethod::Pca) {
    // Box the removed generators in the frame U of their principal axes: R = U (U^T R), and
    // U^T R is enclosed by diag(|U^T R| 1). U comes from a floating-point SVD, so this is an
    // outer approximation only up to the orthogonality error of U (about 1e-15 relative).
    Eigen::MatrixXd R(n, m - keep);
    Eigen::Index r = 0;
    for (auto it = removed_begin; it != idx.end(); ++it) R.col(r++) = G.col(*it);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullU);
    const Eigen::MatrixXd U = svd.matrixU();
    Eigen::VectorXd s;
    {
      const Eigen::MatrixXd P = U.transpose() * R;
      RoundUpward up;
      s = P.cwiseAbs().rowwise().sum();
    }
    Eigen::MatrixXd out(n, keep + n);
    for (Eigen::Index k = 0; k < keep; ++k) out.col(k) = G.col(idx[static_cast<std::size_t>(k)]);
    out.rightCols(n) = U * s.asDiagonal();
    return Zonotope(z.center(), std::move(out));
  }

  // Girard / Combastel: the removed generators' interval hull, radii rounded up.
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  {
    RoundUpward up;
    for (auto it = removed_begin; it != idx.end(); ++it) s += G.col(*it).cwiseAbs();
  }
  Eigen::Index nonzero = 0;
  for (Eigen::Index i = 0; i < n; ++i) nonzero += (s(i) != 0);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, keep + nonzero);
  for (Eigen::Index k = 0; k < keep; ++k) out.col(k) = G.col(idx[static_cast<std::size_t>(k)]);
  for (Eigen::Index i = 0, j = keep; i < n; ++i)
    if (s(i) != 0) out(i, j++) = s(i);
  return Zonotope(z.center(), std::move(out));
}

}  // namespace switchyard
