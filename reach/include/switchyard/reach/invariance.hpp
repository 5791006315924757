#pragma once
// Assumption 1 of the paper as a computed result: for which references r every trajectory
// from S_i(r) stays in X_i for all t >= 0.
//
// The proof is a restart argument on the tube of [0, T] (T its last sample). If
//   (a) the tube stays in X_i on every segment of [0, T],
//   (b) the tube's set at T lies inside S_i(r), and
//   (c) the disturbance bound does not grow: T is in the last disturbance piece and that
//       piece's set lies inside every earlier piece's set,
// then a state at T is again a start state whose admissible disturbances are among those of
// the start, so by time invariance and induction every later state lies in the tube of
// [0, T], hence in X_i. (a) and (b) are checked for all r of a reference box at once. (a) is
// checked face by face of X_i against the tube's support in the face's normal, with the balls of
// S_i exact (the support of a linear image of a ball is a norm; no box cover of a ball above
// 2-D) and the r-part exact over the box (reach/src/tube_support.hpp). (b) uses the tube's set
// at T, where it has shrunk to about the disturbance's limit set, with the r-part enclosed as an
// interval box (outward rounded).

#include <limits>
#include <optional>
#include <string>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::reach {

enum class InvarianceVerdict {
  Proven,        ///< for every r in R_i
  ProvenOnPart,  ///< for every r in `references`, a box inside R_i (the largest found, not proven maximal)
  Unknown,       ///< not proven for any reference box tried (not a proof that it fails)
};

/// The one spelling (docs/reach.md): "proven", "proven-on-part", "unknown".
const char* to_string(InvarianceVerdict v);

struct InvarianceResult {
  InvarianceVerdict verdict = InvarianceVerdict::Unknown;
  std::optional<Box> references;  ///< where proven: R_i itself when Proven
  double restart_time = 0.0;      ///< T of the argument above
  std::string reason;             ///< how it was proven, or what failed
};

struct InvarianceOptions {
  /// Unbounded reference coordinates that the tube depends on are tried on [-cap, cap].
  double unbounded_cap = 100.0;
  /// Halvings of the reference box towards the tube's reference origin before giving up, of
  /// the search for the largest such box, and of each face's push outwards from there.
  int bisections = 12;
};

/// The restart time T must lie in the last disturbance piece: `options` with the horizon
/// extended to at least the start of that piece plus the given horizon.
TubeOptions invariance_tube_options(const SetpointMode& mode, TubeOptions options);

/// Preconditions: tube = mode_tube(mode, ...), best with invariance_tube_options.
InvarianceResult prove_invariance(const SetpointMode& mode, const ModeTube& tube,
                                  const InvarianceOptions& options = {});

}  // namespace switchyard::reach
