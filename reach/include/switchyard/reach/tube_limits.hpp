#pragma once
// What a tube may cost, checked before any work: mode_tube refuses a mode and options beyond
// these limits with a message that names the limit and the setting to change, and the library
// loader applies the same check, so that a library that loads is one whose tubes are computed.

#include <cstddef>
#include <string>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::reach {

struct TubeLimits {
  /// Samples per tube: ⌈horizon / step⌉ + 1 (the convergence rule may stop earlier).
  double max_samples = 1e6;
  /// ‖A‖∞ · step: the enclosure between two samples grows like e^{‖A‖ step}; past this it is
  /// too coarse to prove anything (and its series bound is no longer computed).
  double max_step_norm = 64.0;
  /// The stored tube, estimated as samples · (3k² + 3k) doubles.
  double max_bytes = 2.0 * 1024 * 1024 * 1024;
  /// Arithmetic operations, estimated as samples · k³ · (1 + max_order).
  double max_operations = 1e11;
};

/// The estimates that the limits are compared with.
struct TubeCost {
  double samples = 0, step_norm = 0, bytes = 0, operations = 0;
};
TubeCost tube_cost(const SetpointMode& mode, const TubeOptions& options);

/// Throws std::invalid_argument when the options are invalid (step not finite and > 0,
/// horizon not finite and > 0, max_order < 2, ball_generators < 2) or the tube of `mode`
/// would exceed a limit. The message names the mode, the estimate, the limit and what to
/// change (for instance the largest step that passes). Preconditions: validate(mode) passes.
void check_tube_limits(const SetpointMode& mode, const TubeOptions& options, const TubeLimits& limits = {});

}  // namespace switchyard::reach
