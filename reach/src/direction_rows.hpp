#pragma once
// The tube's sets in one direction at every sample (DirectionRows), shared by every target
// with a row in that direction, and the tube's axis samples they are read from.

#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "pair_table.hpp"

namespace switchyard::reach::detail {

/// Where a table's direction rows come from: the tube's shared samples and its cache (shared),
/// or one pass over the samples per kind (streamed); base: a tube with the same maps whose
/// cached rows give α and d (the base tube of a split table, whose own rows are cached in its
/// tube). Thread-safe.
struct DirectionSource {
  const ModeTube& tube;
  const AxisSamples* shared = nullptr;
  const ModeTube* base = nullptr;
  Eigen::Index mi = 0;
  /// The rows of point sets (segments false) or segment sets in each direction of dirs.
  std::vector<std::shared_ptr<const DirectionRows>> operator()(bool segments, const std::vector<Eigen::VectorXd>& dirs) const;

 private:
  std::vector<std::shared_ptr<const DirectionRows>> cached_streamed(bool segments,
                                                                    const std::vector<Eigen::VectorXd>& dirs) const;
};

}  // namespace switchyard::reach::detail
