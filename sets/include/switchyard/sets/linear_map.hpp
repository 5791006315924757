#pragma once
// Linear and affine images, translations.

#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/box.hpp>
#include <switchyard/sets/hpolytope.hpp>
#include <switchyard/sets/zonotope.hpp>

#include <Eigen/Core>

namespace switchyard {

/// M Z = (M c, M G), M is k x n (k >= 1) with finite entries; computed in double (rounded to
/// nearest, not an enclosure).
Zonotope linear_map(const Eigen::Ref<const Eigen::MatrixXd>& M, const Zonotope& z);
/// M Box for a bounded box, as a zonotope.
Zonotope linear_map(const Eigen::Ref<const Eigen::MatrixXd>& M, const Box& b);
/// M Z + t.
Zonotope affine_map(const Eigen::Ref<const Eigen::MatrixXd>& M, const Zonotope& z,
                    const Eigen::Ref<const Eigen::VectorXd>& t);

/// Z + t, and likewise for the other set types (Box bounds rounded outward, HPolytope offsets
/// b + A t rounded outward, so the result contains the exact translate).
Zonotope translate(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& t);
Box translate(const Box& b, const Eigen::Ref<const Eigen::VectorXd>& t);
Ball translate(const Ball& b, const Eigen::Ref<const Eigen::VectorXd>& t);
HPolytope translate(const HPolytope& p, const Eigen::Ref<const Eigen::VectorXd>& t);

}  // namespace switchyard
