#include <switchyard/sets/zonotope.hpp>

#include "check.hpp"

namespace switchyard {

Zonotope::Zonotope(Eigen::VectorXd center, Eigen::MatrixXd generators)
    : center_(std::move(center)), generators_(std::move(generators)) {
  detail::require_positive_dim(center_.size(), "Zonotope");
  if (generators_.rows() != center_.size()) {
    // An n x 0 matrix built as MatrixXd() has 0 rows: accept it as "no generators".
    if (generators_.size() == 0)
      generators_.resize(center_.size(), 0);
    else
      detail::require_same_dim(center_.size(), generators_.rows(), "Zonotope(center, generators): rows of generators");
  }
  detail::require_finite(center_, "Zonotope center");
  detail::require_finite(generators_, "Zonotope generators");
}

Zonotope::Zonotope(Eigen::VectorXd center) : Zonotope(std::move(center), Eigen::MatrixXd()) {}

}  // namespace switchyard
