#pragma once
// Small helpers shared by the sets test files.

#include <initializer_list>

#include <Eigen/Dense>
#include <switchyard/sets.hpp>

namespace sets_test {

inline Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) r(i++) = x;
  return r;
}

/// Z = (1, 2) + [[1, 0, 1], [0, 2, 1]] ξ: the hexagon with vertices (-1,-1), (1,-1), (3,1),
/// (3,5), (1,5), (-1,3), used by several tests.
inline switchyard::Zonotope hexagon() {
  return switchyard::Zonotope(vec({1, 2}), (Eigen::MatrixXd(2, 3) << 1, 0, 1, 0, 2, 1).finished());
}

}  // namespace sets_test
