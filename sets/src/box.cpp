#include <switchyard/sets/box.hpp>

#include "check.hpp"

#include <cmath>
#include <limits>

namespace switchyard {

Box::Box(Eigen::VectorXd lower, Eigen::VectorXd upper, Boundary boundary)
    : lower_(std::move(lower)), upper_(std::move(upper)), boundary_(boundary) {
  detail::require_positive_dim(lower_.size(), "Box");
  detail::require_same_dim(lower_.size(), upper_.size(), "Box(lower, upper): size of upper");
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < lower_.size(); ++i) {
    const double l = lower_(i), u = upper_(i);
    if (std::isnan(l) || std::isnan(u)) detail::fail(fmt::format("Box: coordinate {} has a NaN bound", i));
    if (!(l <= u)) detail::fail(fmt::format("Box: expected lower <= upper, got [{}, {}] in coordinate {}", l, u, i));
    if (l == inf || u == -inf)
      detail::fail(fmt::format("Box: expected lower < +inf and upper > -inf, got [{}, {}] in coordinate {}", l, u, i));
  }
}

Box Box::unbounded(Eigen::Index n) {
  detail::require_positive_dim(n, "Box::unbounded");
  constexpr double inf = std::numeric_limits<double>::infinity();
  return Box(Eigen::VectorXd::Constant(n, -inf), Eigen::VectorXd::Constant(n, inf));
}

Eigen::VectorXd Box::center() const {
  if (!is_bounded()) detail::fail("Box::center: expected a bounded box");
  // l/2 + u/2 cannot overflow, unlike (l + u)/2.
  return 0.5 * lower_ + 0.5 * upper_;
}

Eigen::VectorXd Box::radius() const { return 0.5 * upper_ - 0.5 * lower_; }

bool Box::is_bounded() const { return lower_.allFinite() && upper_.allFinite(); }

bool Box::is_bounded(Eigen::Index i) const {
  if (i < 0 || i >= dim()) detail::fail(fmt::format("Box::is_bounded: coordinate {} not in [0, {})", i, dim()));
  return std::isfinite(lower_(i)) && std::isfinite(upper_(i));
}

}  // namespace switchyard
