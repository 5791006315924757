#include <switchyard/model/lyapunov.hpp>

#include <complex>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

namespace switchyard::model {

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C) {
  const Eigen::Index n = A.rows();
  if (n < 1 || A.cols() != n || C.rows() != n || C.cols() != n)
    throw std::invalid_argument(fmt::format("solve_lyapunov: expected A and C square of the same size >= 1, found {} x {} and {} x {}",
                                            A.rows(), A.cols(), C.rows(), C.cols()));
  if (!A.allFinite() || !C.allFinite()) throw std::invalid_argument("solve_lyapunov: expected finite entries");
  const Eigen::ComplexSchur<Eigen::MatrixXd> schur(A);
  if (schur.info() != Eigen::Success) throw std::invalid_argument("solve_lyapunov: the Schur decomposition did not converge");
  const Eigen::MatrixXcd& T = schur.matrixT();
  const Eigen::MatrixXcd& U = schur.matrixU();
  const Eigen::MatrixXcd F = -(U.adjoint() * C.cast<std::complex<double>>() * U);
  // Tᴴ Y + Y T = F, T upper triangular: entry (i, j) needs Y(k, j), k < i, and Y(i, k), k < j.
  Eigen::MatrixXcd Y = Eigen::MatrixXcd::Zero(n, n);
  const double scale = T.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      std::complex<double> s = F(i, j);
      for (Eigen::Index k = 0; k < i; ++k) s -= std::conj(T(k, i)) * Y(k, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= Y(i, k) * T(k, j);
      const std::complex<double> den = std::conj(T(i, i)) + T(j, j);
      if (std::abs(den) <= 1e-14 * scale)
        throw std::invalid_argument("solve_lyapunov: eigenvalues λ_i + conj(λ_j) = 0 (to working precision): no unique solution");
      Y(i, j) = s / den;
    }
  const Eigen::MatrixXd X = (U * Y * U.adjoint()).real();
  return 0.5 * (X + X.transpose());
}

}  // namespace switchyard::model
