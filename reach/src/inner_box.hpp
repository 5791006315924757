#pragma once
// A proven box inside R^ij when the hull of the consistent grid pairs is not proven: the hull
// shrunk about a consistent pair until the box test proves it, then grown face by face.
// docs/reach.md, "Completeness on first-order families".

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "rij_search.hpp"

namespace switchyard::reach::detail {

/// Whether S_j(r_j) is the same set for every r_j (no shift): then Pre_i(S_j(r_j), r_i) does not
/// depend on r_j, and R^ij = P × R_j is a product whatever the shape of P.
bool target_fixed(const SetpointMode& to);

/// The grid of a pair whose target does not move with r_j, over r_i alone (r_j at the centre of
/// the capped R_j): as many points per axis as the budget allows over m_i axes instead of
/// m_i + m_j (the verdicts do not depend on r_j). Its size in `grid`.
std::vector<Eigen::VectorXd> ri_grid_points(const PairSearch& ps, const PairOptions& options, GridSize& grid);

/// The index of the pair of `good` (non-empty) nearest the pairs' centroid.
std::size_t nearest_to_centroid(const std::vector<Eigen::VectorXd>& good);

/// From the consistent pairs `good` (non-empty) and their hull [hlo, hi]: the box c + s (hull − c)
/// with c the consistent pair nearest the pairs' centroid and the largest s in [0, 1] found by
/// bisection (12 steps) that the box test proves, then grown by grow_box. With rj_whole, the r_j
/// part is all of R_j (capped where unbounded) throughout: a fixed target's rows do not involve
/// r_j. Returns false when no box is proven (not even the pair c); else [lo, hi] is proven and
/// ps.proven_entry is its entry.
bool shrunk_hull_box(PairSearch& ps, const std::vector<Eigen::VectorXd>& good, const Eigen::VectorXd& hlo,
                     const Eigen::VectorXd& hhi, bool rj_whole, Eigen::VectorXd& lo, Eigen::VectorXd& hi);

}  // namespace switchyard::reach::detail
