#pragma once
// Axis-aligned box {x : lower <= x <= upper} (strict inequalities when Open).

#include <switchyard/sets/boundary.hpp>

#include <Eigen/Core>

namespace switchyard {

/// An axis-aligned box in R^n, n >= 1. A coordinate may be free: lower(i) = -inf and/or
/// upper(i) = +inf. Zero-width coordinates (lower == upper) are allowed; an Open box with a
/// zero-width coordinate is empty and contains nothing.
///
/// Invariants (checked by the constructor, std::invalid_argument otherwise): equal sizes >= 1,
/// no NaN, lower <= upper, lower < +inf and upper > -inf.
class Box {
 public:
  Box(Eigen::VectorXd lower, Eigen::VectorXd upper, Boundary boundary = Boundary::Closed);

  /// R^n: every coordinate free.
  static Box unbounded(Eigen::Index n);

  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  Eigen::Index dim() const { return lower_.size(); }
  Boundary boundary() const { return boundary_; }

  /// Midpoint (lower + upper) / 2. Precondition: is_bounded().
  Eigen::VectorXd center() const;
  /// Half-widths (upper - lower) / 2 (+inf for a free coordinate).
  Eigen::VectorXd radius() const;
  bool is_bounded() const;
  bool is_bounded(Eigen::Index i) const;

 private:
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  Boundary boundary_;
};

}  // namespace switchyard
