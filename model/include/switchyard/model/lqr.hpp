#pragma once
// Linear-quadratic regulator gains: the continuous algebraic Riccati equation (CARE)
//     Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q = 0,   K = R⁻¹ Bᵀ P,
// solved with Eigen by the matrix sign function of the Hamiltonian matrix (Roberts 1971, with
// Byers' 1987 determinant scaling), then refined by Newton-Kleinman steps (Kleinman 1968).
// Debian 12 packages no maintained C++ CARE solver; this method needs only LU, QR and a
// Lyapunov solver (docs/modelling.md, "Gains").

#include <string>

#include <Eigen/Core>

#include <switchyard/reach/hurwitz.hpp>

namespace switchyard::model {

struct LqrOptions {
  int max_sign_iterations = 100;    ///< sign-function iterations (quadratic convergence: ~10-20 used)
  double sign_tolerance = 1e-13;    ///< stop when ‖Z_{k+1} − Z_k‖₁ ≤ tol ‖Z_{k+1}‖₁
  int newton_steps = 3;             ///< Newton-Kleinman refinements of P (0: none)
};

struct LqrResult {
  Eigen::MatrixXd K;  ///< m_u × n, u = −K x
  Eigen::MatrixXd P;  ///< n × n, symmetric positive semidefinite
  /// ‖Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q‖_F / max(1, ‖P‖_F), in floating point.
  double relative_residual = 0.0;
  int sign_iterations = 0;
  reach::HurwitzProof closed_loop;  ///< of A − B K (proven, or lqr throws)
};

/// The stabilising solution of the CARE and its gain. Preconditions (std::invalid_argument
/// otherwise): A n × n, B n × m_u, Q n × n symmetric positive semidefinite, R m_u × m_u symmetric
/// positive definite (Cholesky), finite entries; (A, B) stabilisable and (Q, A) detectable, so
/// that the Hamiltonian has no eigenvalue on the imaginary axis (otherwise: "the sign iteration
/// did not converge"). Throws when A − B K is not proven Hurwitz (reach::prove_hurwitz).
LqrResult lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
              const LqrOptions& options = {});

/// ‖Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q‖_F, in floating point (for tests and reports).
double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                     const Eigen::MatrixXd& P);

}  // namespace switchyard::model
