#pragma once
// A sound test that a matrix is Hurwitz (every eigenvalue has a negative real part).
//
// Floating-point eigenvalues can be arbitrarily wrong for non-normal matrices (Eigen returns
// -1, -1 for [[-1, 1e16], [2e-16, -1]], whose eigenvalues are -1 ± sqrt(2)), so a verdict
// "Hurwitz" is never taken from them. Instead a Lyapunov certificate is checked: if P = P^T
// with P ≻ 0 and -(A^T P + P A) ≻ 0 then A is Hurwitz (Lyapunov's theorem, exact arithmetic).

#include <Eigen/Core>

#include <string>

namespace switchyard::reach {

enum class HurwitzStatus {
  /// A is Hurwitz in exact arithmetic (a Lyapunov certificate was verified with outward
  /// rounding).
  Proven,
  /// Neither proven nor refuted (too close to marginal, too ill-conditioned, or too large).
  NotProven,
  /// A is not Hurwitz in exact arithmetic: trace(A) >= 0 or, for n <= 3, (-1)^n det(A) <= 0
  /// (necessary conditions of Hurwitz stability), proven with outward rounding.
  Refuted,
};

struct HurwitzProof {
  HurwitzStatus status = HurwitzStatus::NotProven;
  /// Why the status holds, one clause without a trailing period (e.g. "the Lyapunov
  /// certificate P could not be verified positive definite (pivot 3 of P)").
  std::string reason;
  /// The largest real part of Eigen's floating-point eigenvalues: an estimate, not a bound
  /// (NaN when the eigenvalue iteration failed). Only for messages.
  double abscissa_estimate = 0.0;
  bool proven() const { return status == HurwitzStatus::Proven; }
};

/// Largest dimension prove_hurwitz attempts (above it: NotProven, "too large"). The work is
/// O(n^3): a complex Schur decomposition, a triangular Lyapunov solve, two products and two
/// interval Cholesky factorizations.
inline constexpr Eigen::Index kHurwitzMaxDim = 1000;

/// Scales A by a power of two (exact), solves A^T P + P A = -I numerically (complex Schur form,
/// Bartels-Stewart back substitution), symmetrises P, and verifies with outward-rounded
/// arithmetic that P ≻ 0 and Q = -(A^T P + P A) ≻ 0 by interval Cholesky factorizations
/// (every pivot with a positive lower bound, so every symmetric matrix in the interval hull is
/// positive definite). Proven only then; Refuted from the necessary conditions above;
/// otherwise NotProven. Preconditions (std::invalid_argument otherwise): A square, n >= 1,
/// finite entries.
HurwitzProof prove_hurwitz(const Eigen::MatrixXd& A);

/// A message for a matrix that was not proven Hurwitz: "it is not Hurwitz: <reason> ..." or
/// "it could not be proven Hurwitz: <reason> ...", with the abscissa estimate.
std::string hurwitz_failure_message(const HurwitzProof& proof);

}  // namespace switchyard::reach
