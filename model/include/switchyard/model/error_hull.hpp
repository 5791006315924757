#pragma once
// The interval hull of a tube's tracking errors on one segment, over the whole reference box.

#include <cstddef>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets/interval.hpp>

namespace switchyard::model {

/// Encloses e = x_T(t) − x*_T(r) for every t ∈ [t_s, t_{s+1}] and every r in the mode's reference
/// box (tracked coordinates, in the order of mode.tracked). Outward rounded.
/// Preconditions: tube = reach::mode_tube(mode, ...), segment + 1 < tube.size(). When the error
/// depends on the reference (the initial set does not move with the equilibrium) the reference
/// box must be bounded in those directions; std::invalid_argument otherwise.
IntervalVector error_hull(const reach::SetpointMode& mode, const reach::ModeTube& tube, std::size_t segment);

}  // namespace switchyard::model
