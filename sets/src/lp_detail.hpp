#pragma once
// The Sadraddini-Tedrake containment linear program (private header).

#include <switchyard/sets/zonotope.hpp>

#include <optional>

namespace switchyard::detail {

/// min t s.t. G_y Gamma = G_x, G_y beta = c_x - c_y, |Gamma| 1 + |beta| <= t (row-wise), for
/// inner X = (c_x, G_x) and outer Y = (c_y, G_y). t <= 1 is sufficient for X ⊆ Y
/// (Sadraddini and Tedrake, "Linear encodings for polytope containment problems", CDC 2019).
/// Solved by COIN-OR Clp (dual simplex) in floating point; the caller verifies.
struct StLp {
  double t;
  Eigen::MatrixXd Gamma;          // m_y x m_x
  Eigen::VectorXd beta;           // m_y
  Eigen::VectorXd center_dual;    // duals of the n rows G_y beta = c_x - c_y (a direction)
};
std::optional<StLp> solve_st_lp(const Zonotope& outer, const Zonotope& inner);

}  // namespace switchyard::detail
