#include <switchyard/sets/hpolytope.hpp>

#include "check.hpp"

#include <cmath>

namespace switchyard {

HPolytope::HPolytope(Eigen::MatrixXd A, Eigen::VectorXd b, Boundary boundary)
    : A_(std::move(A)), b_(std::move(b)), boundary_(boundary) {
  detail::require_positive_dim(A_.cols(), "HPolytope (columns of A)");
  detail::require_same_dim(A_.rows(), b_.size(), "HPolytope(A, b): size of b vs rows of A");
  detail::require_finite(A_, "HPolytope A");
  for (Eigen::Index k = 0; k < b_.size(); ++k)
    if (std::isnan(b_(k)) || b_(k) == -std::numeric_limits<double>::infinity())
      detail::fail(fmt::format("HPolytope: expected b finite or +inf, got {} in row {}", b_(k), k));
}

}  // namespace switchyard
