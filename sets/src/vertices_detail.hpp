#pragma once
// The angular order of a 2-D zonotope's generators (private header, used by vertices_2d and by
// the exact Zonotope ⊆ Ball test in 2-D).

#include <switchyard/sets/zonotope.hpp>

#include <vector>

namespace switchyard::detail {

/// Non-zero generators of a 2-D zonotope, each flipped into the half-plane y > 0 or
/// (y == 0, x > 0), grouped by exact direction and the groups sorted by angle in [0, pi).
/// Vertex k (k = 0..groups-1) of the lower chain has sign +flip for the generators of groups
/// < k and -flip for the others; the other chain is its negation.
struct GeneratorChain2d {
  std::vector<Eigen::Index> index;  // original column of each non-zero generator
  std::vector<int> flip;            // +1 or -1, per entry of `index`
  std::vector<int> group;           // group rank (0-based), per entry of `index`
  int groups = 0;
};

GeneratorChain2d generator_chain_2d(const Zonotope& z);

}  // namespace switchyard::detail
