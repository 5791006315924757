#pragma once
// Zonotope {c + G xi : ||xi||_inf <= 1}, always closed and bounded.

#include <Eigen/Core>

namespace switchyard {

/// A zonotope in R^n, n >= 1, with center c and generators the columns of G (n x m, m >= 0;
/// zero columns are allowed and mean nothing). Entries must be finite
/// (std::invalid_argument otherwise).
class Zonotope {
 public:
  Zonotope(Eigen::VectorXd center, Eigen::MatrixXd generators);
  /// The point {center}.
  explicit Zonotope(Eigen::VectorXd center);

  const Eigen::VectorXd& center() const { return center_; }
  const Eigen::MatrixXd& generators() const { return generators_; }
  Eigen::Index dim() const { return center_.size(); }
  Eigen::Index num_generators() const { return generators_.cols(); }
  /// Number of generators divided by the dimension.
  double order() const { return static_cast<double>(generators_.cols()) / static_cast<double>(center_.size()); }

 private:
  Eigen::VectorXd center_;
  Eigen::MatrixXd generators_;
};

}  // namespace switchyard
