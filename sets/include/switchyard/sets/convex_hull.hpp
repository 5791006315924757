#pragma once
// Enclosure of the convex hull of two zonotopes.

#include <switchyard/sets/zonotope.hpp>

namespace switchyard {

/// Girard (HSCC 2005): with Z1 = (c1, G1), Z2 = (c2, G2), G1 the one with more generators and
/// G1 = [G1a, G1b] where G1a has as many columns as G2,
/// CH(Z1, Z2) ⊆ ((c1 + c2)/2, [(G1a + G2)/2, (c1 - c2)/2, (G1a - G2)/2, G1b]).
/// (A point l x1 + (1 - l) x2 is the new center plus the listed generators with coefficients of
/// magnitude <= 1; Girard 2005.)
/// An outer approximation in exact arithmetic; computed in double (rounded to nearest).
Zonotope convex_hull_enclosure(const Zonotope& a, const Zonotope& b);

}  // namespace switchyard
