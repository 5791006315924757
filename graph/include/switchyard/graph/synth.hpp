#pragma once
// Synthetic mode libraries for scale tests: a flight-guidance-like product of lateral,
// vertical and speed setpoint regulators over the 5-D state [y, vy, h, vh, V].

#include <cstddef>
#include <cstdint>

#include <switchyard/graph/library.hpp>

namespace switchyard::graph {

/// `modes` distinct modes, reproducible from `seed` (splitmix64). Each mode combines
///  - a lateral regulator: track hold (tracks y and vy, reference y in a narrow window, initial
///    ball around the setpoint that moves with it) or lateral-rate (tracks vy in a band, y free,
///    fixed initial box on vy);
///  - a vertical regulator: altitude hold or vertical speed, the same two shapes on (h, vh);
///  - a speed regulator on V (band, fixed initial box).
/// The reference is r = [lateral, vertical, speed] (3-D); error dynamics are block diagonal
/// (critically damped second order for holds, first order for rates) with a small bounded
/// disturbance. Switching between modes is possible where bands overlap and holds are entered
/// from holds nearby, so the graph is neither empty nor complete.
ModeLibrary synthetic_library(std::size_t modes, std::uint64_t seed);

}  // namespace switchyard::graph
