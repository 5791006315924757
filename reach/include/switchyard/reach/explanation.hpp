#pragma once
// Why a verdict came out as it did: the inequality that decided it (or limited it), where and
// when, and by how much it holds or fails (docs/graph.md, "Explanations"). A plain value:
// numbers, enums and short strings, so that stores and exports can write every field.

#include <limits>
#include <string>
#include <vector>

namespace switchyard::reach {

/// The set whose inequality decided (or limited) the verdict.
enum class DecidingSet {
  None,     ///< nothing to point at (a verdict reached before any set was compared)
  S_from,   ///< S_i(r_i) itself: it already lies inside S_j (t* = 0), or a state of it is the witness
  S_to,     ///< S_j(r_j): the tube enters its inner approximation (or the equilibrium stays outside it)
  X_from,   ///< X_i: the tube leaves it (or could not be shown inside it) before the entry
  R,        ///< the reference sets: R^ij is not a product over them, or the grid over them found nothing
  W,        ///< the disturbance: the tube converged to its limit set, which does not fit S_j
  Horizon,  ///< the tube (or the pair horizon) ended before the tube entered S_j
};

/// What would decide an Unknown (what the analysis would need to change), or None.
enum class Hint {
  None,
  FinerStep,         ///< the segment enclosure between samples loses the margin (a smaller step)
  LongerHorizon,     ///< the tube was still shrinking when it ended (a longer horizon or pair horizon)
  TighterBallCover,  ///< the zonotope cover of a ball of S_i costs more than the margin
  SplitStates,       ///< the whole S_i fails the inequality in the approximation: analyse parts of it
};

/// The spellings of docs/graph.md: "none", "S_from", "S_to", "X_from", "R", "W", "horizon";
/// "none", "finer-step", "longer-horizon", "tighter-ball-cover", "split-states".
const char* to_string(DecidingSet s);
const char* to_string(Hint h);

struct Explanation {
  DecidingSet set = DecidingSet::None;
  /// The inequality in words: "v <= 2.05", "facet 3 of S_hold's 32-gon over (p, v)"; empty
  /// when no single inequality decided (set None, R).
  std::string inequality;
  /// The state coordinate the inequality bounds (−1: it is not one coordinate's bound), and
  /// its index among the set's rows as the analysis orders them (−1: none).
  int coordinate = -1;
  int face = -1;
  /// The references the margin was computed at: a point (lower == upper) or, for a product
  /// box, the box (the margin is then the worst over it). Empty when no reference was used.
  std::vector<double> from_ref_lower, from_ref_upper, to_ref_lower, to_ref_upper;
  /// When: a sample (time_lower == time_upper), a segment [time_lower, time_upper] between
  /// samples, or +inf for "forever" (the equilibrium). NaN: no time.
  double time_lower = std::numeric_limits<double>::quiet_NaN();
  double time_upper = std::numeric_limits<double>::quiet_NaN();
  /// b − a·x over the approximation (a normalised to unit length): > 0 the inequality holds with
  /// that much room, < 0 it fails by that much. In state units, rounded to nearest: what the
  /// verdict rests on is the upward-rounded test, this is for a reader. NaN: not measured.
  double margin = std::numeric_limits<double>::quiet_NaN();
  /// For the ball-cover hint: how much of the margin the cover of S_i's ball(s) costs in this
  /// inequality's direction at this time (>= 0); NaN when not computed.
  double cover_loss = std::numeric_limits<double>::quiet_NaN();
  Hint hint = Hint::None;
};

/// The explanation in words, numbers at %.6g (one line, no trailing newline).
std::string describe(const Explanation& e);

}  // namespace switchyard::reach
