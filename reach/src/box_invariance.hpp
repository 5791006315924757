#pragma once
// X_i kept for all time by an invariant box in error coordinates, without the tube: the
// argument that proves X_i when S_i touches the boundary of a closed X_i, where every tube
// enclosure (outward rounded, bloated between samples) pokes out. docs/reach.md, "X_i kept by
// an invariant box".

#include <Eigen/Dense>

#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::reach::detail {

/// Whether every trajectory from S_i(r) stays in X_i for all t >= 0, for every r of the box
/// [r_lo, r_hi], proven (outward-rounded interval arithmetic) by this argument: with
/// E(r) = the interval hull of (S_i(r) − x*(r)) and 0 (tracked coordinates), E(r) is a box
/// that the error dynamics ė ∈ A e + B W (W the hull of every disturbance piece) never leave
/// (at each face the field points inward or along it: Nagumo's condition, sufficient for a
/// closed convex set and a Lipschitz inclusion with convex compact values), and
/// x*(r) + E(r), the hull of S_i(r) and x*(r), lies in X_i. Applies when S_i's blocks over
/// tracked coordinates are boxes with finite bounds and X_i's blocks are boxes (any boundary;
/// an open X_i must hold the hull strictly); false otherwise, and whenever a condition fails
/// (sound: false is "not shown", never "fails").
bool x_kept_by_invariant_box(const SetpointMode& mode, const Eigen::VectorXd& r_lo, const Eigen::VectorXd& r_hi);

}  // namespace switchyard::reach::detail
