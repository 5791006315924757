// lqr (lqr.hpp): Hamiltonian sign function, then Newton-Kleinman.
//
// H = [A, −G; −Q, −Aᵀ] with G = B R⁻¹ Bᵀ. With (A, B) stabilisable and (Q, A) detectable, H has
// n eigenvalues in each open half-plane, and the stable invariant subspace is the range of
// [I; P] for the stabilising P. The sign function W = sign(H) (limit of Z ← (Z/c + c Z⁻¹)/2,
// c = |det Z|^{1/(2n)}) has W + I vanishing on that subspace, so
//     [W12; W22 + I] P = −[W11 + I; W21]
// (an overdetermined, consistent system: least squares by column-pivoting QR). Newton-Kleinman
// then solves (A − B K_k)ᵀ P + P (A − B K_k) = −(Q + K_kᵀ R K_k), K_k = R⁻¹ Bᵀ P_k, which
// converges quadratically from any stabilising K_0 and removes the sign iteration's rounding.

#include <switchyard/model/lqr.hpp>

#include <switchyard/model/lyapunov.hpp>

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace switchyard::model {

namespace {

void check(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (n < 1 || A.cols() != n) throw std::invalid_argument(fmt::format("lqr: expected A square n x n, n >= 1, found {} x {}", A.rows(), A.cols()));
  if (B.rows() != n || m < 1) throw std::invalid_argument(fmt::format("lqr: expected B {} x m_u, m_u >= 1, found {} x {}", n, B.rows(), B.cols()));
  if (Q.rows() != n || Q.cols() != n) throw std::invalid_argument(fmt::format("lqr: expected Q {} x {}, found {} x {}", n, n, Q.rows(), Q.cols()));
  if (R.rows() != m || R.cols() != m) throw std::invalid_argument(fmt::format("lqr: expected R {} x {}, found {} x {}", m, m, R.rows(), R.cols()));
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) throw std::invalid_argument("lqr: expected finite entries");
  if (Q != Q.transpose()) throw std::invalid_argument("lqr: expected Q symmetric");
  if (R != R.transpose()) throw std::invalid_argument("lqr: expected R symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> qe(Q);
  if (qe.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, qe.eigenvalues().cwiseAbs().maxCoeff()))
    throw std::invalid_argument(fmt::format("lqr: expected Q positive semidefinite, its smallest eigenvalue is {}", qe.eigenvalues().minCoeff()));
  if (Eigen::LLT<Eigen::MatrixXd>(R).info() != Eigen::Success) throw std::invalid_argument("lqr: expected R positive definite");
}

}  // namespace

double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                     const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd G = B * Eigen::LLT<Eigen::MatrixXd>(R).solve(B.transpose());
  return (A.transpose() * P + P * A - P * G * P + Q).norm();
}

LqrResult lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
              const LqrOptions& options) {
  check(A, B, Q, R);
  const Eigen::Index n = A.rows();
  const Eigen::LLT<Eigen::MatrixXd> Rl(R);
  const Eigen::MatrixXd G = B * Rl.solve(B.transpose());
  Eigen::MatrixXd Z(2 * n, 2 * n);
  Z << A, -G, -Q, -A.transpose();
  LqrResult out;
  bool converged = false;
  for (int it = 1; it <= options.max_sign_iterations; ++it) {
    out.sign_iterations = it;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Z);
    const Eigen::MatrixXd Zi = lu.inverse();
    // Byers' scaling c = |det Z|^{1/(2n)}, from the LU diagonal as a sum of logs (no overflow).
    const double logdet = lu.matrixLU().diagonal().cwiseAbs().array().log().sum();
    const double c = std::isfinite(logdet) ? std::exp(logdet / static_cast<double>(2 * n)) : 1.0;
    const Eigen::MatrixXd next = 0.5 * (Z / c + c * Zi);
    if (!next.allFinite()) break;
    const double change = (next - Z).cwiseAbs().colwise().sum().maxCoeff();
    const double size = next.cwiseAbs().colwise().sum().maxCoeff();
    Z = next;
    if (change <= options.sign_tolerance * size) {
      converged = true;
      break;
    }
  }
  if (!converged)
    throw std::invalid_argument(fmt::format("lqr: the sign iteration of the Hamiltonian did not converge in {} iterations: it has "
                                            "eigenvalues on or near the imaginary axis ((A, B) not stabilisable or (Q, A) not "
                                            "detectable?)",
                                            options.max_sign_iterations));
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
  rhs << -(Z.topLeftCorner(n, n) + I), -Z.bottomLeftCorner(n, n);
  Eigen::MatrixXd P = lhs.colPivHouseholderQr().solve(rhs);
  P = (0.5 * (P + P.transpose())).eval();
  for (int s = 0; s < options.newton_steps; ++s) {
    const Eigen::MatrixXd K = Rl.solve(B.transpose() * P);
    const Eigen::MatrixXd Acl = A - B * K;
    if (!reach::prove_hurwitz(Acl).proven()) break;  // Newton needs a stabilising start
    const Eigen::MatrixXd next = solve_lyapunov(Acl, Q + K.transpose() * R * K);
    if (!next.allFinite()) break;
    if (care_residual(A, B, Q, R, next) > care_residual(A, B, Q, R, P)) break;  // no better: keep P
    P = next;
  }
  out.P = P;
  out.K = Rl.solve(B.transpose() * P);
  out.relative_residual = care_residual(A, B, Q, R, P) / std::max(1.0, P.norm());
  out.closed_loop = reach::prove_hurwitz(A - B * out.K);
  if (!out.closed_loop.proven())
    throw std::invalid_argument(fmt::format("lqr: the closed loop A - BK of the computed gain {}",
                                            reach::hurwitz_failure_message(out.closed_loop)));
  return out;
}

}  // namespace switchyard::model
