#pragma once
// Cartesian product of sets, each over its own block of coordinates of R^n.

#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/box.hpp>
#include <switchyard/sets/hpolytope.hpp>
#include <switchyard/sets/zonotope.hpp>

#include <Eigen/Core>

#include <variant>
#include <vector>

namespace switchyard {

/// {x in R^n : x[coords_k] in set_k for every block k}. Blocks use disjoint coordinates;
/// coordinates in no block are free. Example (the paper's S_1 of the helicopter):
/// ProductSet(8) with Ball over {0,1}, Ball over {2,3}, Ball over {4,5,6,7}.
class ProductSet {
 public:
  using Block = std::variant<Box, Ball, Zonotope, HPolytope>;
  struct Entry {
    std::vector<Eigen::Index> coords;
    Block set;
  };

  /// R^dim, dim >= 1, with no blocks yet.
  explicit ProductSet(Eigen::Index dim);

  /// Adds a block. Preconditions (std::invalid_argument otherwise): coords non-empty, each in
  /// [0, dim), distinct, in no earlier block, and coords.size() == the set's dimension.
  ProductSet& add(std::vector<Eigen::Index> coords, Block set);

  const std::vector<Entry>& blocks() const { return blocks_; }
  Eigen::Index dim() const { return dim_; }

 private:
  Eigen::Index dim_;
  std::vector<Entry> blocks_;
  std::vector<bool> used_;
};

/// Dimension of any block alternative.
Eigen::Index dim(const ProductSet::Block& b);

}  // namespace switchyard
