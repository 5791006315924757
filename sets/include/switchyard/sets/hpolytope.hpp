#pragma once
// Polyhedron in halfspace form {x : A x <= b} (strict when Open).

#include <switchyard/sets/boundary.hpp>

#include <Eigen/Core>

namespace switchyard {

/// {x : A x <= b} in R^n (n = A.cols() >= 1), m = A.rows() >= 0 constraints (m = 0 is R^n).
/// It need not be bounded or non-empty. Entries of A are finite; b may hold +inf (a vacuous
/// row) but no NaN and no -inf (std::invalid_argument otherwise).
class HPolytope {
 public:
  HPolytope(Eigen::MatrixXd A, Eigen::VectorXd b, Boundary boundary = Boundary::Closed);

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::VectorXd& b() const { return b_; }
  Eigen::Index dim() const { return A_.cols(); }
  Eigen::Index num_constraints() const { return A_.rows(); }
  Boundary boundary() const { return boundary_; }

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
  Boundary boundary_;
};

}  // namespace switchyard
