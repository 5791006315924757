#pragma once
// Assumption 1 in the graph: every mode's proven references (reach::prove_invariance), and the
// restriction of the pairwise results R^ij to them, so that no transition, link or plan uses a
// reference for which the mode is not proven to keep its trajectories in X_i for all t >= 0.

#include <string>
#include <vector>

#include <switchyard/reach/invariance.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/pair_analysis.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::graph {

/// Assumption 1 for one mode. `graph_tube` (may be null) is the tube the graph computed with
/// `options`; it is reused when it reaches into the last disturbance piece, otherwise a longer
/// tube is computed (reach::invariance_tube_options). A tube that cannot be computed makes the
/// verdict Unknown with the reason (never an exception for a valid mode).
reach::InvarianceResult mode_assumption1(const reach::SetpointMode& mode, const reach::TubeOptions& options,
                                         const reach::ModeTube* graph_tube);

/// Restricts the N x N results (row-major, pairs[i * N + j] = R^ij) to the proven references:
/// a product box R_i^ij x R_j^ij (and a largest product) becomes its intersection with
/// P_i x P_j, P the proven box of each mode. A box that does not meet P_i (or P_j), or a mode
/// proven nowhere, turns the pair Unknown with a reason that names the mode and Assumption 1.
/// Every kept pair is a subset of the original one, so every verdict stays sound; the entry
/// times stay bounds (over a larger box). Throws std::invalid_argument when the sizes disagree.
void restrict_to_assumption1(std::vector<reach::PairAnalysis>& pairs, const std::vector<reach::InvarianceResult>& assumption1,
                             const std::vector<std::string>& mode_names);

}  // namespace switchyard::graph
