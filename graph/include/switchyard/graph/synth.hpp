#pragma once
// Synthetic mode libraries for scale tests: a flight-guidance-like product of lateral,
// vertical and speed setpoint regulators over the 5-D state [y, vy, h, vh, V], and variants of
// it (more channels, square initial sets, larger disturbances).

#include <cstddef>
#include <cstdint>

#include <switchyard/graph/library.hpp>

namespace switchyard::graph {

/// The family's shape. The defaults are the published scale library (the seed table of
/// docs/graph.md, the golden files); the others vary what a pair's analysis meets, so that
/// speed and completeness are not measured on one family only.
struct SynthOptions {
  /// Guidance channels besides speed (1–4): 2 is lateral and vertical, state [y, vy, h, vh, V];
  /// each more adds a position and a rate (z_k, vz_k) before V and one reference coordinate.
  int channels = 2;
  /// The initial set of a hold about its setpoint: an open disc of radius 1 (as published), or
  /// the open square of half-width 0.85 (between the disc's inscribed and circumscribed squares).
  bool hold_ball = true;
  /// Half-width of the disturbance box on every tracked coordinate.
  double disturbance = 0.01;
};

/// `modes` distinct modes, reproducible from `seed` (splitmix64). Each mode combines
///  - per channel a regulator: a hold (tracks the position and its rate, reference in a narrow
///    window, initial set around the setpoint that moves with it) or a rate (tracks the rate in
///    a band, the position free, fixed initial box on the rate); channel 0 is lateral (TRK rate
///    / LOC hold), channel 1 vertical (VS / ALT), further ones CR<k> / CH<k>;
///  - a speed regulator on V (band, fixed initial box).
/// The reference is r = [channel 0, ..., speed]; error dynamics are block diagonal (critically
/// damped second order for holds, first order for rates) with a small bounded disturbance.
/// Switching between modes is possible where bands overlap and holds are entered from holds
/// nearby, so the graph is neither empty nor complete. Throws std::invalid_argument for
/// modes = 0, channels outside 1–4, or a disturbance that is negative or not finite.
ModeLibrary synthetic_library(std::size_t modes, std::uint64_t seed, const SynthOptions& options = {});

}  // namespace switchyard::graph
