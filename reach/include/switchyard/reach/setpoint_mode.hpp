#pragma once
// A control mode as reach sees it: a setpoint regulator whose closed loop, written in error
// coordinates, is linear with a bounded disturbance and whose equilibrium is affine in the
// reference. This is the data model shared by reach, graph (mode library files) and the apps.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/sets.hpp>

namespace switchyard::reach {

/// w(t) ∈ set for t < until (and t ≥ the previous piece's until). Pieces are ordered by
/// `until`; the last piece has until = +infinity. A piecewise-constant bound lets a mode state
/// a linearisation remainder that shrinks as the tube converges.
struct DisturbancePiece {
  double until = std::numeric_limits<double>::infinity();
  Zonotope set;  ///< in R^p, p = B.cols()
};

/// Closed-loop error dynamics over the tracked coordinates: ė = A e + B w, w(t) ∈ W(t).
/// Preconditions (checked by validate): A is k×k and Hurwitz, B is k×p, every piece's set is
/// p-dimensional and finite. No pieces means no disturbance.
struct ErrorDynamics {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
  std::vector<DisturbancePiece> disturbance;
};

/// Mode q_i with a constant reference r ∈ R_i (the paper's Section 5 setting).
///
/// State x ∈ R^n. The equilibrium is x*(r) = equilibrium_offset + equilibrium_map · r. The
/// error e = x[tracked] − x*(r)[tracked] obeys `dynamics`; coordinates not in `tracked` are
/// free: the mode does not control them, the tracked dynamics do not depend on them, and both
/// S_i and X_i must leave them unbounded (positions in cruise).
///
/// Initial set: S_i(r) = initial_base ⊕ {initial_shift · r}. A set that moves with the
/// reference (hover: a ball around the setpoint) has initial_shift = equilibrium_map; a fixed
/// set (cruise: a velocity box) has initial_shift = 0. Any other affine dependence is allowed.
/// Constraints X_i do not move with r (the paper's X_i are fixed).
struct SetpointMode {
  std::string name;
  std::vector<std::string> state_names;  ///< n names, for messages and plots
  Box references;                        ///< R_i ⊂ R^m; may be unbounded (hover: R²)
  Eigen::VectorXd equilibrium_offset;    ///< n
  Eigen::MatrixXd equilibrium_map;       ///< n × m
  std::vector<Eigen::Index> tracked;     ///< k distinct coordinates, in the order of e
  ErrorDynamics dynamics;
  ProductSet initial_base;               ///< n-D
  Eigen::MatrixXd initial_shift;         ///< n × m
  ProductSet constraints;                ///< X_i, n-D; blocks are Box or HPolytope (open or closed)

  Eigen::Index state_dim() const { return equilibrium_offset.size(); }
  Eigen::Index reference_dim() const { return references.dim(); }
  Eigen::VectorXd equilibrium(const Eigen::VectorXd& r) const {
    return equilibrium_offset + equilibrium_map * r;
  }
};

/// The largest finite number a mode may hold (validate): tubes and pair analyses multiply and
/// add such numbers a few dozen times, which stays far from overflow.
inline constexpr double kMaxModeMagnitude = 1e100;

/// Throws std::invalid_argument naming the mode and the field when the mode is malformed:
/// dimension mismatches, NaN/inf where finite numbers are needed, A not Hurwitz (with its
/// spectral abscissa), an initial set that bounds a free coordinate, an empty set, a finite
/// number larger than 1e100 in absolute value (so that no analysis overflows).
void validate(const SetpointMode& mode);

}  // namespace switchyard::reach
