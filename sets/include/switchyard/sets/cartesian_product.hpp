#pragma once
// Cartesian products A x B (coordinates of A first).

#include <switchyard/sets/box.hpp>
#include <switchyard/sets/hpolytope.hpp>
#include <switchyard/sets/zonotope.hpp>

namespace switchyard {

/// ([c_a; c_b], blkdiag(G_a, G_b)).
Zonotope cartesian_product(const Zonotope& a, const Zonotope& b);
/// [l_a; l_b] .. [u_a; u_b]. Precondition: equal boundaries (a product of an open and a
/// closed box is neither).
Box cartesian_product(const Box& a, const Box& b);
/// {(x, y) : A_a x <= b_a, A_b y <= b_b}. Precondition: equal boundaries.
HPolytope cartesian_product(const HPolytope& a, const HPolytope& b);

}  // namespace switchyard
