#pragma once
// Pontryagin (Minkowski) difference P ⊖ Z = {x : x + Z ⊆ P}.

#include <switchyard/sets/box.hpp>
#include <switchyard/sets/hpolytope.hpp>
#include <switchyard/sets/zonotope.hpp>

#include <optional>

namespace switchyard {

/// {x : A x <= b - A c - sum_j |A g_j|} row-wise (exact in real arithmetic); the offsets are
/// rounded down, so the result is contained in the exact difference (an inner approximation by
/// at most a few ulps). May be empty. Precondition: equal dimensions; std::invalid_argument when
/// an offset overflows to -inf (h_Z(a_k) beyond the double range). Rows with b_k = +inf stay.
HPolytope pontryagin_difference(const HPolytope& p, const Zonotope& z);

/// [l - c + s, u - c - s] with s = |G| 1, rounded inward; nullopt when empty. Free coordinates
/// stay free. Same boundary.
std::optional<Box> pontryagin_difference(const Box& b, const Zonotope& z);

}  // namespace switchyard
