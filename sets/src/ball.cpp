#include <switchyard/sets/ball.hpp>

#include "check.hpp"

#include <cmath>

namespace switchyard {

Ball::Ball(Eigen::VectorXd center, double radius, Boundary boundary)
    : center_(std::move(center)), radius_(radius), boundary_(boundary) {
  detail::require_positive_dim(center_.size(), "Ball");
  detail::require_finite(center_, "Ball center");
  if (!std::isfinite(radius_) || radius_ < 0)
    detail::fail(fmt::format("Ball: expected a finite radius >= 0, got {}", radius_));
}

}  // namespace switchyard
