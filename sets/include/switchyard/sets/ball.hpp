#pragma once
// Euclidean ball {x : ||x - c||_2 <= r} (strict when Open).

#include <switchyard/sets/boundary.hpp>

#include <Eigen/Core>

namespace switchyard {

/// A Euclidean ball in R^n, n >= 1. The center is finite, the radius finite and >= 0
/// (std::invalid_argument otherwise). An Open ball of radius 0 is empty.
class Ball {
 public:
  Ball(Eigen::VectorXd center, double radius, Boundary boundary = Boundary::Closed);

  const Eigen::VectorXd& center() const { return center_; }
  double radius() const { return radius_; }
  Eigen::Index dim() const { return center_.size(); }
  Boundary boundary() const { return boundary_; }

 private:
  Eigen::VectorXd center_;
  double radius_;
  Boundary boundary_;
};

}  // namespace switchyard
