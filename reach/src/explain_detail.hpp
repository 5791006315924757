#pragma once
// Explanations of the pair analysis' verdicts (explain.cpp): the margins of the table's rows,
// recomputed in round-to-nearest at the references (a point or a box) the verdict was decided
// at. They never decide anything: the verdicts come from the upward-rounded scans.

#include <cstddef>
#include <optional>

#include <Eigen/Dense>

#include <switchyard/reach/explanation.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

#include "pair_table.hpp"

namespace switchyard::reach::detail {

/// A box of references (r_i ∈ [ri_lo, ri_hi], r_j ∈ [rj_lo, rj_hi]); a point when lo == hi.
struct RefRange {
  Eigen::VectorXd ri_lo, ri_hi, rj_lo, rj_hi;
  static RefRange point(const Eigen::VectorXd& ri, const Eigen::VectorXd& rj) { return {ri, ri, rj, rj}; }
};

/// The tube entered at sample `entry`: the tightest of the entry rows at t* and of the X_i rows
/// on the segments before it (the smaller margin limits the verdict).
Explanation explain_entered(const SetpointMode& from, const SetpointMode& to, const PairTable& t, const RefRange& r,
                            std::size_t entry);

/// The tube did not enter by the horizon (or X_i was not shown first): the X_i row that fails
/// first, else the entry rows' closest approach; with the hint of what would decide it.
/// x_fail_segment: the segment on which the upward scan failed X_i, when known.
Explanation explain_undecided(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                              const PairTable& t, const RefRange& r, double horizon,
                              std::optional<std::size_t> x_fail_segment = std::nullopt);

/// The equilibrium x*(r_i) at a point: the outer row of S_j it violates most (margin < 0).
Explanation explain_equilibrium(const SetpointMode& from, const SetpointMode& to, const PairTable& t,
                                const RefRange& r);

/// S_i(r_i) inside S_j(r_j) and X_i at t = 0 (no margin measured).
Explanation explain_initial_inside(const RefRange& r);

/// An exit witness: the X_i outer row `row` it violates at `time`, by `excess` (> 0).
Explanation explain_exit(const SetpointMode& from, const PairTable& t, const RefRange& r, std::size_t row, double time,
                         double excess);

}  // namespace switchyard::reach::detail
