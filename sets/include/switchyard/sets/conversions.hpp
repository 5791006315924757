#pragma once
// Conversions between set representations.

#include <switchyard/sets/box.hpp>
#include <switchyard/sets/hpolytope.hpp>
#include <switchyard/sets/limits.hpp>
#include <switchyard/sets/zonotope.hpp>

namespace switchyard {

/// The box as a zonotope (center, diag(radius)); zero-width coordinates give no generator.
/// Precondition: b.is_bounded() (std::invalid_argument otherwise). The boundary is dropped
/// (a zonotope is closed): the result is the closure of b.
Zonotope to_zonotope(const Box& b);
/// {x : x_i <= u_i, -x_i <= -l_i} for bounded coordinates only (free coordinates add no row);
/// same boundary.
HPolytope halfspaces(const Box& b);
/// Facet enumeration of a full-dimensional zonotope: for each (n-1)-subset of generators that
/// spans a hyperplane, the rows ±a (normal scaled to ||a||_inf = 1) with offsets h_Z(±a)
/// rounded up. The result contains Z in exact arithmetic and equals it up to the rounding of
/// the normals (about 1e-16 relative). Rows may repeat when generators are parallel.
/// Preconditions (std::invalid_argument otherwise): the generators span R^n, max_facets in
/// [0, limits::kMaxFacets]. Size limits (SizeLimitError): 2 C(m, n-1) <= max_facets for the m
/// non-zero generators, and the enumeration's work C(m, n-1) (n^3 + n m) <= limits::kMaxFacetWork.
HPolytope halfspaces(const Zonotope& z, long max_facets = 100000);

}  // namespace switchyard
