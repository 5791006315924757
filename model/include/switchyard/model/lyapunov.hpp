#pragma once
// The continuous Lyapunov equation Aᵀ X + X A = −C, numerically.

#include <Eigen/Core>

namespace switchyard::model {

/// X with Aᵀ X + X A = −C (C symmetric; X symmetric), by the Bartels-Stewart method on the
/// complex Schur form A = U T Uᴴ (back substitution for Tᴴ Y + Y T = −Uᴴ C U, X = Re(U Y Uᴴ),
/// symmetrised). A floating-point solution, not a verified one (prove_hurwitz verifies its own).
/// Preconditions (std::invalid_argument otherwise): A square n >= 1, C n × n, finite entries,
/// no two eigenvalues with λ_i + conj(λ_j) = 0 to working precision (A Hurwitz suffices).
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C);

}  // namespace switchyard::model
