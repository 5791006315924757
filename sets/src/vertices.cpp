#include <switchyard/sets/limits.hpp>
#include <switchyard/sets/vertices.hpp>

#include "check.hpp"
#include "orient2d.hpp"
#include "vertices_detail.hpp"

#include <algorithm>
#include <numeric>

namespace switchyard {

namespace detail {

GeneratorChain2d generator_chain_2d(const Zonotope& z) {
  if (z.dim() != 2) fail(fmt::format("vertices_2d: expected a 2-D zonotope, got dimension {}", z.dim()));
  const Eigen::MatrixXd& G = z.generators();
  std::vector<Eigen::Index> idx;
  std::vector<Eigen::Vector2d> up(static_cast<std::size_t>(G.cols()));
  std::vector<int> flip_of(static_cast<std::size_t>(G.cols()), 1);
  for (Eigen::Index j = 0; j < G.cols(); ++j) {
    Eigen::Vector2d g = G.col(j);
    if (g.x() == 0 && g.y() == 0) continue;
    int f = 1;
    if (g.y() < 0 || (g.y() == 0 && g.x() < 0)) {
      g = -g;
      f = -1;
    }
    up[static_cast<std::size_t>(j)] = g;
    flip_of[static_cast<std::size_t>(j)] = f;
    idx.push_back(j);
  }
  // In the half-open upper half-plane, a precedes b by angle iff cross(a, b) > 0; with an
  // exactly signed cross product this is a strict weak order (ties = parallel).
  std::stable_sort(idx.begin(), idx.end(), [&](Eigen::Index a, Eigen::Index b) {
    return cross2(up[static_cast<std::size_t>(a)], up[static_cast<std::size_t>(b)]) > 0;
  });
  GeneratorChain2d out;
  int group = -1;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const auto j = static_cast<std::size_t>(idx[k]);
    if (k == 0 || cross2(up[static_cast<std::size_t>(idx[k - 1])], up[j]) != 0) ++group;
    out.index.push_back(idx[k]);
    out.flip.push_back(flip_of[j]);
    out.group.push_back(group);
  }
  out.groups = group + 1;
  return out;
}

}  // namespace detail

std::vector<Eigen::Vector2d> vertices_2d(const Zonotope& z) {
  const detail::GeneratorChain2d chain = detail::generator_chain_2d(z);
  const Eigen::Vector2d c = z.center();
  if (chain.groups == 0) return {c};
  // Merged group directions.
  std::vector<Eigen::Vector2d> dir(static_cast<std::size_t>(chain.groups), Eigen::Vector2d::Zero());
  for (std::size_t k = 0; k < chain.index.size(); ++k)
    dir[static_cast<std::size_t>(chain.group[k])] += chain.flip[k] * z.generators().col(chain.index[k]);
  Eigen::Vector2d total = Eigen::Vector2d::Zero();
  for (const auto& g : dir) total += g;
  // Lower chain v_k = c + 2 P_k - T (P_k = sum of the first k directions), upper chain 2c - v_k.
  std::vector<Eigen::Vector2d> v;
  v.reserve(2 * dir.size());
  Eigen::Vector2d prefix = Eigen::Vector2d::Zero();
  for (const auto& g : dir) {
    v.push_back(c + 2 * prefix - total);
    prefix += g;
  }
  const std::size_t p = v.size();
  for (std::size_t k = 0; k < p; ++k) v.push_back(2 * c - v[k]);
  return v;
}

std::vector<Eigen::VectorXd> sign_vertices(const Zonotope& z, int max_log2) {
  if (max_log2 < 0 || max_log2 > limits::kMaxVertexLog2)
    detail::fail(fmt::format("sign_vertices: expected max_log2 in [0, {}], got {}", limits::kMaxVertexLog2, max_log2));
  std::vector<Eigen::Index> nz;
  for (Eigen::Index j = 0; j < z.num_generators(); ++j)
    if (!z.generators().col(j).isZero(0)) nz.push_back(j);
  if (nz.size() > static_cast<std::size_t>(max_log2))
    throw SizeLimitError(fmt::format("sign_vertices: expected at most {} non-zero generators, got {}", max_log2, nz.size()));
  const std::uint64_t count = std::uint64_t{1} << nz.size();
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t s = 0; s < count; ++s) {
    Eigen::VectorXd x = z.center();
    for (std::size_t k = 0; k < nz.size(); ++k) {
      if ((s >> k) & 1U)
        x += z.generators().col(nz[k]);
      else
        x -= z.generators().col(nz[k]);
    }
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace switchyard
