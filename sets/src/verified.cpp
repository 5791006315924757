#include "verified.hpp"

#include <switchyard/sets/interval.hpp>

#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>

namespace switchyard::detail {

namespace {

// Upper bound of ||I - X B||_inf under outward rounding.
double residual_norm_upper(const Eigen::MatrixXd& X, const Eigen::MatrixXd& B) {
  const Eigen::Index n = B.rows();
  double theta = 0;
  {
    RoundUpward up;
    for (Eigen::Index i = 0; i < n; ++i) {
      double row = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        UpwardInterval s(i == j ? 1.0 : 0.0);
        for (Eigen::Index k = 0; k < n; ++k) s -= UpwardInterval(X(i, k)) * UpwardInterval(B(k, j));
        row += std::max(-s.lower(), s.upper());
      }
      theta = std::max(theta, row);
    }
    opaque(theta);
  }
  return theta;
}

}  // namespace

std::optional<double> inverse_norm_bound(const Eigen::MatrixXd& B) {
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(B);
  const Eigen::MatrixXd X = lu.inverse();
  if (!X.allFinite()) return std::nullopt;
  const double theta = residual_norm_upper(X, B);
  if (!(theta < 1)) return std::nullopt;
  double bound;
  {
    RoundUpward up;
    const double xnorm = X.cwiseAbs().rowwise().sum().maxCoeff();  // rounded up
    const double denom = -(theta - 1);                              // <= 1 - theta
    bound = xnorm / denom;
    opaque(bound);
  }
  return bound;
}

std::optional<VectorEnclosure> verified_solve(const Eigen::MatrixXd& M, const Eigen::VectorXd& b) {
  const Eigen::Index n = M.rows();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  const Eigen::MatrixXd R = lu.inverse();
  if (!R.allFinite()) return std::nullopt;
  const Eigen::VectorXd x = R * b;
  const double theta = residual_norm_upper(R, M);
  if (!(theta < 1)) return std::nullopt;
  // ||x* - x||_inf <= ||R (b - M x)||_inf / (1 - theta).
  VectorEnclosure e{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  {
    RoundUpward up;
    Eigen::VectorXd rabs(n);  // |b - M x| upper bounds
    for (Eigen::Index i = 0; i < n; ++i) {
      UpwardInterval s(b(i));
      for (Eigen::Index k = 0; k < n; ++k) s -= UpwardInterval(M(i, k)) * UpwardInterval(x(k));
      rabs(i) = std::max(-s.lower(), s.upper());
    }
    double znorm = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      double s = 0;
      for (Eigen::Index k = 0; k < n; ++k) s += std::abs(R(i, k)) * rabs(k);
      znorm = std::max(znorm, s);
    }
    const double delta = znorm / (-(theta - 1));
    e.hi = x.array() + delta;
    e.lo = -((-x.array()) + delta);
    memory_barrier();
  }
  return e;
}

std::optional<Basis> certified_basis(const Eigen::MatrixXd& G) {
  const Eigen::Index n = G.rows();
  if (G.cols() < n) return std::nullopt;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(G);
  if (qr.rank() < n) return std::nullopt;
  Basis basis;
  Eigen::MatrixXd B(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index j = qr.colsPermutation().indices()(k);
    basis.cols.push_back(j);
    B.col(k) = G.col(j);
  }
  const std::optional<double> norm = inverse_norm_bound(B);
  if (!norm) return std::nullopt;
  basis.inverse_norm = *norm;
  return basis;
}

}  // namespace switchyard::detail
