#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/reduce_order.hpp>

#include "check.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <functional>
#include <cmath>
#include <numeric>
#include <vector>

namespace switchyard {

namespace {

void check_method(ReductionMethod method) {
  if (method != ReductionMethod::Girard && method != ReductionMethod::Combastel && method != ReductionMethod::Pca)
    detail::fail(fmt::format("reduce_order: expected ReductionMethod Girard, Combastel or Pca, got the value {}",
                             static_cast<int>(method)));
}

// Indices of the `keep` generators with the largest score, in increasing column order.
// Scratch buffers are thread_local so that reduction in a loop does not allocate them anew.
const std::vector<Eigen::Index>& top_generators(const Eigen::MatrixXd& G, Eigen::Index keep, ReductionMethod method) {
  thread_local std::vector<double> score;
  thread_local std::vector<Eigen::Index> idx;
  const auto m = static_cast<std::size_t>(G.cols());
  score.resize(m);
  idx.resize(m);
  const Eigen::Index n = G.rows();
  if (method == ReductionMethod::Combastel) {
    for (Eigen::Index j = 0; j < G.cols(); ++j) score[static_cast<std::size_t>(j)] = G.col(j).squaredNorm();
  } else {
    detail::kernels::girard_scores(G.data(), n, G.cols(), score.data());
  }
  // The kept set is "larger score first, ties by lower column": the `keep`-th largest score τ
  // (one selection on the scores, no sorting), then one pass in column order keeps the
  // scores above τ and the first ties at τ, so both parts come out in increasing column order.
  if (keep <= 0 || keep >= G.cols()) {
    std::iota(idx.begin(), idx.end(), Eigen::Index{0});
    return idx;
  }
  thread_local std::vector<double> sorted;
  sorted.assign(score.begin(), score.end());
  const auto kth = sorted.begin() + static_cast<std::ptrdiff_t>(keep - 1);
  std::nth_element(sorted.begin(), kth, sorted.end(), std::greater<>());
  const double tau = *kth;
  std::size_t above = 0;
  for (double v : score) above += (v > tau);
  std::size_t ties = static_cast<std::size_t>(keep) - above;  // ties at τ still to keep
  std::size_t front = 0, back = static_cast<std::size_t>(keep);
  for (std::size_t j = 0; j < m; ++j) {
    bool kept = score[j] > tau;
    if (!kept && score[j] == tau && ties > 0) {
      kept = true;
      --ties;
    }
    idx[kept ? front++ : back++] = static_cast<Eigen::Index>(j);
  }
  return idx;
}

// Girard / Combastel: the removed generators' interval hull, radii rounded up (so the box
// contains them in exact arithmetic). Throws if a radius overflows.
Eigen::VectorXd removed_box(const Eigen::MatrixXd& G, const std::vector<Eigen::Index>& idx, Eigen::Index keep) {
  Eigen::VectorXd s(G.rows());
  const auto removed = static_cast<std::size_t>(keep);
  {
    RoundUpward up;
    detail::kernels::abs_row_sums_of(G.data(), G.rows(), idx.data() + removed,
                                     static_cast<Eigen::Index>(idx.size() - removed), s.data());
  }
  // The kept columns and the center are those of a valid zonotope; only the box can overflow.
  detail::require_finite(s, "reduce_order: enclosing box");
  return s;
}

}  // namespace

Zonotope reduce_order(Zonotope&& z, double order, ReductionMethod method) {
  check_method(method);
  if (method == ReductionMethod::Pca) return reduce_order(static_cast<const Zonotope&>(z), order, method);
  if (!(order >= 1)) detail::fail(fmt::format("reduce_order: expected order >= 1, got {}", order));
  const Eigen::Index n = z.dim(), m = z.num_generators();
  const double cap = std::floor(order * static_cast<double>(n));
  if (static_cast<double>(m) <= cap) return std::move(z);
  const Eigen::Index keep = static_cast<Eigen::Index>(cap) - n;
  const std::vector<Eigen::Index>& idx = top_generators(z.generators(), keep, method);
  auto [c, g] = std::move(z).take();
  // The box of the removed columns first (compaction overwrites them), on the stack for the
  // dimensions of reach loops. Radii rounded up: the box contains them in exact arithmetic.
  constexpr Eigen::Index kStackDim = 32;
  double stack_box[kStackDim];
  std::vector<double> heap_box;
  double* s = stack_box;
  if (n > kStackDim) {
    heap_box.resize(static_cast<std::size_t>(n));
    s = heap_box.data();
  }
  {
    RoundUpward up;
    detail::kernels::abs_row_sums_of(g.data(), n, idx.data() + keep, m - keep, s);
  }
  // The kept columns and the center are those of a valid zonotope; only the box can overflow.
  detail::require_finite(Eigen::Map<const Eigen::VectorXd>(s, n), "reduce_order: enclosing box");
  // Compact the kept columns to the front: idx[0..keep) is increasing, so idx[k] >= k and each
  // source column is read before anything overwrites it.
  double* G = g.data();
  for (Eigen::Index k = 0; k < keep; ++k) {
    const Eigen::Index from = idx[static_cast<std::size_t>(k)];
    if (from != k)
      for (Eigen::Index i = 0; i < n; ++i) G[k * n + i] = G[from * n + i];  // n is small: no memmove call
  }
  Eigen::Index nonzero = 0;
  for (Eigen::Index i = 0; i < n; ++i) nonzero += (s[i] != 0);
  g.conservativeResize(Eigen::NoChange, keep + nonzero);
  G = g.data();
  std::fill(G + keep * n, G + (keep + nonzero) * n, 0.0);
  for (Eigen::Index i = 0, j = keep; i < n; ++i)
    if (s[i] != 0) G[(j++) * n + i] = s[i];
  return Zonotope(std::move(c), std::move(g), detail::Unchecked{});
}

Zonotope reduce_order(const Zonotope& z, double order, ReductionMethod method) {
  check_method(method);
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

  const Eigen::VectorXd s = removed_box(G, idx, keep);
  Eigen::Index nonzero = 0;
  for (Eigen::Index i = 0; i < n; ++i) nonzero += (s(i) != 0);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, keep + nonzero);
  for (Eigen::Index k = 0; k < keep; ++k) out.col(k) = G.col(idx[static_cast<std::size_t>(k)]);
  for (Eigen::Index i = 0, j = keep; i < n; ++i)
    if (s(i) != 0) out(i, j++) = s(i);
  return Zonotope(z.center(), std::move(out), detail::Unchecked{});
}

}  // namespace switchyard
