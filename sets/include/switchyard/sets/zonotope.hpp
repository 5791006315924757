#pragma once
// Zonotope {c + G xi : ||xi||_inf <= 1}, always closed and bounded.

#include <Eigen/Core>

#include <utility>

namespace switchyard {

namespace detail {
/// Tag of the constructor that skips validation: for the library's own operations, which
/// guarantee what the checking constructor verifies (rows of G = size of c >= 1, every entry
/// finite). Not for user input.
struct Unchecked {};
}  // namespace detail

/// A zonotope in R^n, n >= 1, with center c and generators the columns of G (n x m, m >= 0;
/// zero columns are allowed and mean nothing). Entries must be finite
/// (std::invalid_argument otherwise).
class Zonotope {
 public:
  Zonotope(Eigen::VectorXd center, Eigen::MatrixXd generators);
  /// The point {center}.
  explicit Zonotope(Eigen::VectorXd center);
  /// Precondition (not checked): center.size() >= 1, generators.rows() == center.size(), all
  /// entries finite.
  Zonotope(Eigen::VectorXd center, Eigen::MatrixXd generators, detail::Unchecked) noexcept
      : center_(std::move(center)), generators_(std::move(generators)) {}

  const Eigen::VectorXd& center() const { return center_; }
  const Eigen::MatrixXd& generators() const { return generators_; }
  Eigen::Index dim() const { return center_.size(); }
  Eigen::Index num_generators() const { return generators_.cols(); }
  /// Moves the center and the generators out (for operations that reuse the storage of a
  /// temporary); the zonotope is left without storage and must only be destroyed or assigned.
  std::pair<Eigen::VectorXd, Eigen::MatrixXd> take() && { return {std::move(center_), std::move(generators_)}; }
  /// Number of generators divided by the dimension.
  double order() const { return static_cast<double>(generators_.cols()) / static_cast<double>(center_.size()); }

 private:
  Eigen::VectorXd center_;
  Eigen::MatrixXd generators_;
};

}  // namespace switchyard
