#include <switchyard/model/pole_placement.hpp>

#include <switchyard/reach/hurwitz.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace switchyard::model {

namespace {

// The real coefficients of Π (s − p_i), highest first (a_0 = 1), after checking that the poles
// come in conjugate pairs.
std::vector<double> characteristic_polynomial(const std::vector<std::complex<double>>& poles) {
  std::vector<bool> used(poles.size(), false);
  for (std::size_t i = 0; i < poles.size(); ++i) {
    if (!std::isfinite(poles[i].real()) || !std::isfinite(poles[i].imag()))
      throw std::invalid_argument(fmt::format("place_poles: pole {} is not finite", i));
    if (poles[i].imag() == 0.0 || used[i]) continue;
    bool found = false;
    for (std::size_t j = 0; j < poles.size() && !found; ++j) {
      if (j == i || used[j]) continue;
      if (std::abs(poles[j] - std::conj(poles[i])) <= 1e-12 * std::max(1.0, std::abs(poles[i]))) {
        used[i] = used[j] = true;
        found = true;
      }
    }
    if (!found) throw std::invalid_argument(fmt::format("place_poles: pole {} ({} + {}i) has no conjugate partner", i, poles[i].real(), poles[i].imag()));
  }
  std::vector<std::complex<double>> c = {1.0};
  for (const auto& p : poles) {
    std::vector<std::complex<double>> d(c.size() + 1, 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      d[k] += c[k];
      d[k + 1] -= p * c[k];
    }
    c = d;
  }
  std::vector<double> a(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) a[k] = c[k].real();
  return a;
}

}  // namespace

Eigen::MatrixXd place_poles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const std::vector<std::complex<double>>& poles) {
  const Eigen::Index n = A.rows();
  if (n < 1 || A.cols() != n) throw std::invalid_argument(fmt::format("place_poles: expected A square, n >= 1, found {} x {}", A.rows(), A.cols()));
  if (B.rows() != n || B.cols() != 1)
    throw std::invalid_argument(fmt::format("place_poles: expected B {} x 1 (Ackermann's formula is single-input; use place_poles_multi or lqr for "
                                            "several inputs), found {} x {}",
                                            n, B.rows(), B.cols()));
  if (static_cast<Eigen::Index>(poles.size()) != n)
    throw std::invalid_argument(fmt::format("place_poles: expected {} poles, found {}", n, poles.size()));
  if (!A.allFinite() || !B.allFinite()) throw std::invalid_argument("place_poles: expected finite A and B");
  const std::vector<double> a = characteristic_polynomial(poles);
  Eigen::MatrixXd C(n, n);
  C.col(0) = B;
  for (Eigen::Index k = 1; k < n; ++k) C.col(k) = A * C.col(k - 1);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(C);
  const double cond = C.cwiseAbs().colwise().sum().maxCoeff() * lu.inverse().cwiseAbs().colwise().sum().maxCoeff();
  if (!std::isfinite(cond) || cond > 1e12)
    throw std::invalid_argument(fmt::format("place_poles: the controllability matrix [B, AB, ...] is singular or too ill-conditioned "
                                            "(cond_1 about {:.3g} > 1e12): the plant is not controllable, or use lqr",
                                            cond));
  // φ(A) = A^n + a_1 A^{n−1} + ... + a_n I, by Horner.
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(n, n);
  for (std::size_t k = 1; k < a.size(); ++k) phi = (A * phi + a[k] * Eigen::MatrixXd::Identity(n, n)).eval();
  Eigen::RowVectorXd en = Eigen::RowVectorXd::Zero(n);
  en(n - 1) = 1.0;
  const Eigen::RowVectorXd q = Eigen::PartialPivLU<Eigen::MatrixXd>(C.transpose()).solve(en.transpose()).transpose();  // e_nᵀ C⁻¹
  Eigen::MatrixXd K = q * phi;
  const bool stable = std::all_of(poles.begin(), poles.end(), [](const std::complex<double>& p) { return p.real() < 0; });
  if (stable) {
    const reach::HurwitzProof hp = reach::prove_hurwitz(A - B * K);
    if (!hp.proven())
      throw std::invalid_argument(fmt::format("place_poles: the placed closed loop A - BK {} (the placement is too "
                                              "ill-conditioned)",
                                              reach::hurwitz_failure_message(hp)));
  }
  return K;
}

}  // namespace switchyard::model
