#pragma once
// Projection onto chosen coordinates: {x[coords] : x in S}.

#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/box.hpp>
#include <switchyard/sets/zonotope.hpp>

#include <Eigen/Core>

#include <vector>

namespace switchyard {

/// Rows `coords` of c and G. All generator columns are kept, in the same order (also those
/// that become zero), so a coefficient vector xi means the same point before and after.
/// Preconditions: coords non-empty, each in [0, dim). Repeats are allowed.
Zonotope project(const Zonotope& z, const std::vector<Eigen::Index>& coords);
Box project(const Box& b, const std::vector<Eigen::Index>& coords);
/// The projection of a Euclidean ball is the ball of the same radius. Coords must be distinct.
Ball project(const Ball& b, const std::vector<Eigen::Index>& coords);

}  // namespace switchyard
