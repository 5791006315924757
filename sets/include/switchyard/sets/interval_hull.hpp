#pragma once
// Interval hull: the smallest axis-aligned box containing a set.

#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/box.hpp>
#include <switchyard/sets/zonotope.hpp>

namespace switchyard {

/// [c - |G| 1, c + |G| 1], rounded outward so the box contains Z in exact arithmetic.
Box interval_hull(const Zonotope& z);
/// [c - r, c + r] rounded outward; Open if the ball is.
Box interval_hull(const Ball& b);

}  // namespace switchyard
