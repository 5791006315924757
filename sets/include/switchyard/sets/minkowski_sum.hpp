#pragma once
// Minkowski sum A ⊕ B = {a + b : a in A, b in B}.

#include <switchyard/sets/box.hpp>
#include <switchyard/sets/zonotope.hpp>

namespace switchyard {

/// (c_a + c_b, [G_a G_b]). Exact up to the rounding of c_a + c_b. Precondition: equal dims.
Zonotope minkowski_sum(const Zonotope& a, const Zonotope& b);
/// The same, reusing the storage of a temporary `a` (no copy of its generators when the
/// allocation can grow in place): the form a reachability loop's A Z ⊕ W takes.
Zonotope minkowski_sum(Zonotope&& a, const Zonotope& b);
/// Zonotope ⊕ bounded box: the box's half-widths become axis-aligned generators (zero-width
/// coordinates add no generator).
Zonotope minkowski_sum(const Zonotope& a, const Box& b);
/// [l_a + l_b, u_a + u_b] with outward rounding; Open if either operand is Open.
Box minkowski_sum(const Box& a, const Box& b);

}  // namespace switchyard
