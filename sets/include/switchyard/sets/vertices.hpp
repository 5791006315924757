#pragma once
// Vertices of zonotopes.

#include <switchyard/sets/zonotope.hpp>

#include <Eigen/Core>

#include <vector>

namespace switchyard {

/// The vertices of a 2-D zonotope in counter-clockwise order, starting from the lowest vertex
/// c - sum_j g_j (generators flipped to point upward, y > 0 or y = 0 and x > 0). Generators are
/// ordered by angle with exactly signed 2x2 determinants; exactly parallel generators are
/// merged, zero generators dropped, so no three consecutive vertices are collinear in exact
/// arithmetic. Vertex coordinates are rounded to nearest. A zonotope with no non-zero
/// generator gives the single point {c}; one direction gives a segment's 2 end points.
/// Precondition: z.dim() == 2 (std::invalid_argument otherwise).
std::vector<Eigen::Vector2d> vertices_2d(const Zonotope& z);

/// All points c + G s for s in {-1, 1}^m with zero generators dropped (a superset of the
/// vertices). Preconditions: max_log2 in [0, limits::kMaxVertexLog2] (std::invalid_argument
/// otherwise); at most 2^max_log2 points, i.e. m <= max_log2 (SizeLimitError otherwise).
std::vector<Eigen::VectorXd> sign_vertices(const Zonotope& z, int max_log2 = 16);

}  // namespace switchyard
