#pragma once
// Scanning a table over a box of reference pairs: the exact box test (every pair of the box
// enters at one sample), how far a face of a proven box can move, and whether any point of a
// box might enter. docs/reach.md, "The layers".

#include <cstddef>

#include "pair_table.hpp"
#include "row_eval.hpp"

namespace switchyard::reach::detail {

struct BoxScan {
  bool entered = false;
  std::size_t entry_sample = 0;
  std::size_t first_possible = 0;
};

/// What scan_box found out about the X_i rows for one r_i box. Those rows have zero r_j
/// coefficients (term_max of 0, 0 is 0 on any interval), so their verdicts depend on the r_i box
/// alone: growing an r_j face, or scanning the same r_i box again, starts where the last scan
/// stopped.
struct XProgress {
  Eigen::VectorXd lo_i, hi_i;  // the r_i box (size 0: nothing known yet)
  std::size_t shown = 0;       // segments [0, shown) shown inside X_i
  bool failed = false;         // and segment `shown` could not be shown
  /// Known for every r_i box this is keyed to (XRows::whole, when the boxes lie inside the
  /// reference box): segments [0, floor) are shown.
  std::size_t floor = 0;
  /// Keys this to the r_i box of b (forgetting what was known of another box).
  void key(const RefBox& b);
  /// Whether X_i is shown on segments [0, need) for the box of bu (computed inside
  /// RoundUpward, keyed to this), resuming where the last call stopped.
  bool shown_to(const PairTable& t, const BoxUpper& bu, std::size_t need);
};

/// Like scan_point, for a whole box (inside RoundUpward): entered when every pair of the box
/// enters at one sample. The entry is searched from sample `start` on (X_i is still shown from
/// t = 0): a caller that knows that no earlier sample can be the box's entry (the entry of a
/// smaller box it contains) saves the scan; an entry found is proven all the same.
BoxScan scan_box(const PairTable& t, const RefBox& b, double horizon, XProgress* xp = nullptr, std::size_t start = 0);

/// For one face of the box b (coordinate l of (r_i, r_j), its upper side or lower), the
/// position to which it can move outward with the box still inside some sample's polytope.
/// Round to nearest: a proposal, which the caller verifies with scan_box. `start`: b's proven
/// entry sample (earlier samples give no threshold); xp: what is known of X_i for b's r_i box.
double face_limit(const PairTable& t, const RefBox& b, Eigen::Index l, bool upper, double horizon, std::size_t start,
                  XProgress& xp);

/// Whether some point of the (finite) box b, inside R_i, might enter: a necessary condition,
/// each row on its own. False when, at every sample, some entry row fails at every point of the
/// box, or an X_i row fails everywhere on an earlier segment (lower bounds, rounded down): then
/// no point test in the box can succeed.
bool box_may_enter(const PairTable& t, const RefBox& b, double horizon);

}  // namespace switchyard::reach::detail
