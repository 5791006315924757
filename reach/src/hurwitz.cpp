// The Lyapunov certificate behind prove_hurwitz (see hurwitz.hpp).
//
// Steps: (1) an exact similarity D^{-1} A D with D a diagonal of powers of two (balancing, as
// LAPACK's gebal without permutations) and an exact scaling by a power of two: neither changes
// whether A is Hurwitz, and both are checked to be exact (no underflow); (2) the complex Schur
// form A = U T U^H and the back substitution for T^H X + X T = -I, P = Re(U X U^H),
// symmetrised; (3) with upward rounding only (lower bounds as negated upper bounds of the
// negated expression), an enclosure [Q_lo, Q_hi] of Q = -(A^T P + P A) (P A = (A^T P)^T as P is
// symmetric), and interval Cholesky factorizations of P and of [Q_lo, Q_hi].

#include <switchyard/reach/hurwitz.hpp>
#include <switchyard/sets/interval.hpp>

#include <Eigen/Eigenvalues>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <stdexcept>

namespace switchyard::reach {
namespace {

using Cplx = std::complex<double>;

// Powers of two d_i (as exponents) with D^{-1} A D balanced: row and column norms of every
// off-diagonal part within a factor of 2. Returns the balanced matrix when every entry is an
// exact power-of-two multiple of the original one (always, barring underflow), else A itself.
Eigen::MatrixXd balanced(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  std::vector<int> e(static_cast<std::size_t>(n), 0);
  Eigen::MatrixXd B = A;
  for (int sweep = 0; sweep < 32; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0, r = 0;  // off-diagonal norms of column i and row i
      for (Eigen::Index k = 0; k < n; ++k)
        if (k != i) c += std::abs(B(k, i)), r += std::abs(B(i, k));
      if (!(c > 0) || !(r > 0) || !std::isfinite(c) || !std::isfinite(r)) continue;
      // f = 2^k with c f^2 ~ r: scale column i by f and row i by 1/f.
      const int k = static_cast<int>(std::lround(0.5 * std::log2(r / c)));
      if (k == 0 || std::abs(k) > 200) continue;
      B.col(i) *= std::ldexp(1.0, k);
      B.row(i) *= std::ldexp(1.0, -k);
      e[static_cast<std::size_t>(i)] += k;
      changed = true;
    }
    if (!changed) break;
  }
  // B = D^{-1} A D with D = diag(2^e): B_ij = A_ij 2^(e_j - e_i). Check exactness.
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      const int s = e[static_cast<std::size_t>(j)] - e[static_cast<std::size_t>(i)];
      if (std::ldexp(A(i, j), s) != B(i, j) || std::ldexp(B(i, j), -s) != A(i, j)) return A;
    }
  return B;
}

// A / 2^k with max |entry| in [1/2, 1) when that is exact, else A.
Eigen::MatrixXd scaled(const Eigen::MatrixXd& A) {
  const double big = A.cwiseAbs().maxCoeff();
  if (big == 0) return A;
  const int k = std::ilogb(big) + 1;
  Eigen::MatrixXd S = A;
  for (Eigen::Index i = 0; i < S.size(); ++i) S.data()[i] = std::ldexp(A.data()[i], -k);
  for (Eigen::Index i = 0; i < S.size(); ++i)
    if (std::ldexp(S.data()[i], k) != A.data()[i]) return A;
  return S;
}

// Necessary conditions of Hurwitz stability proven false: trace(A) >= 0, or for n <= 3
// (-1)^n det(A) <= 0 (the product of the eigenvalues of a Hurwitz matrix has the sign (-1)^n).
std::optional<std::string> refutation(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  RoundUpward up;
  UpwardInterval tr(0.0);
  for (Eigen::Index i = 0; i < n; ++i) tr += UpwardInterval(A(i, i));
  if (tr.lower() >= 0) return std::string("its trace (the sum of the eigenvalues) is >= 0");
  if (n > 3) return std::nullopt;
  auto x = [&](Eigen::Index i, Eigen::Index j) { return UpwardInterval(A(i, j)); };
  UpwardInterval det(0.0);
  if (n == 1) det = x(0, 0);
  if (n == 2) det = x(0, 0) * x(1, 1) - x(0, 1) * x(1, 0);
  if (n == 3)
    det = x(0, 0) * (x(1, 1) * x(2, 2) - x(1, 2) * x(2, 1)) - x(0, 1) * (x(1, 0) * x(2, 2) - x(1, 2) * x(2, 0)) +
          x(0, 2) * (x(1, 0) * x(2, 1) - x(1, 1) * x(2, 0));
  const UpwardInterval signed_det = (n % 2 == 0) ? det : -det;
  if (signed_det.upper() <= 0)
    return fmt::format("(-1)^n det(A) <= 0 (for n = {}), while a Hurwitz matrix has (-1)^n det(A) > 0", n);
  return std::nullopt;
}

// X with T^H X + X T = C for an upper triangular T (column by column, then row by row: entry
// (i, j) needs X(k, j) for k < i and X(i, k) for k < j). nullopt on a vanishing denominator.
std::optional<Eigen::MatrixXcd> triangular_lyapunov(const Eigen::MatrixXcd& T, const Eigen::MatrixXcd& C) {
  const Eigen::Index n = T.rows();
  Eigen::MatrixXcd X = Eigen::MatrixXcd::Zero(n, n);
  const Eigen::MatrixXcd TH = T.adjoint();  // lower triangular; row i of TH = conj of column i of T
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      Cplx s = C(i, j);
      if (i > 0) s -= TH.row(i).head(i).transpose().cwiseProduct(X.col(j).head(i)).sum();
      if (j > 0) s -= X.row(i).head(j).transpose().cwiseProduct(T.col(j).head(j)).sum();
      const Cplx den = std::conj(T(i, i)) + T(j, j);
      if (den == Cplx(0, 0)) return std::nullopt;
      X(i, j) = s / den;
    }
  return X;
}

// Interval Cholesky of the symmetric interval matrix [lo, hi] (lower triangles read), inside
// RoundUpward. Returns -1 when every pivot has a positive lower bound (then every symmetric
// matrix in [lo, hi] is positive definite), else the failing pivot.
Eigen::Index interval_cholesky(const Eigen::MatrixXd& lo, const Eigen::MatrixXd& hi) {
  const Eigen::Index n = lo.rows();
  // Column i of Llo/Lhi holds row i of the factor L (contiguous for the dot products).
  Eigen::MatrixXd Llo = Eigen::MatrixXd::Zero(n, n), Lhi = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    // d = Q_jj - sum_k L_jk^2: upper bound d_hi, and -d_lo accumulated upward.
    double d_hi = hi(j, j), neg_d_lo = -lo(j, j);
    for (Eigen::Index k = 0; k < j; ++k) {
      const double a = Llo(k, j), b = Lhi(k, j);
      const double sq_hi = std::max(a * a, b * b);
      const double neg_sq_lo = a >= 0 ? (-a) * a : (b <= 0 ? (-b) * b : 0.0);  // >= -(min square)
      d_hi = d_hi + neg_sq_lo;
      neg_d_lo = neg_d_lo + sq_hi;
    }
    opaque(neg_d_lo);
    const double d_lo = -neg_d_lo;
    if (!(d_lo > 0) || !std::isfinite(d_hi)) return j;
    double p_hi = std::sqrt(d_hi), p_lo = std::nextafter(std::sqrt(d_lo), 0.0);  // sqrt rounds up here
    opaque(p_hi), opaque(p_lo);
    if (!(p_lo > 0)) return j;
    Llo(j, j) = p_lo;
    Lhi(j, j) = p_hi;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      // num = Q_ij - sum_k L_ik L_jk.
      double num_hi = hi(i, j), neg_num_lo = -lo(i, j);
      const double* ai = Llo.col(i).data();
      const double* bi = Lhi.col(i).data();
      const double* aj = Llo.col(j).data();
      const double* bj = Lhi.col(j).data();
      for (Eigen::Index k = 0; k < j; ++k) {
        const double prod_hi = std::max(std::max(ai[k] * aj[k], ai[k] * bj[k]), std::max(bi[k] * aj[k], bi[k] * bj[k]));
        const double na = -ai[k], nb = -bi[k];
        const double neg_prod_lo = std::max(std::max(na * aj[k], na * bj[k]), std::max(nb * aj[k], nb * bj[k]));
        num_hi = num_hi + neg_prod_lo;
        neg_num_lo = neg_num_lo + prod_hi;
      }
      // L_ij = num / [p_lo, p_hi], p_lo > 0.
      double q_hi = num_hi >= 0 ? num_hi / p_lo : num_hi / p_hi;
      double neg_q_lo = neg_num_lo <= 0 ? neg_num_lo / p_hi : neg_num_lo / p_lo;
      opaque(q_hi), opaque(neg_q_lo);
      if (!std::isfinite(q_hi) || !std::isfinite(neg_q_lo)) return j;
      Llo.col(i)(j) = -neg_q_lo;
      Lhi.col(i)(j) = q_hi;
    }
  }
  return -1;
}

// Enclosure [lo, hi] of Q = -(A^T P + P A) for a symmetric P, inside RoundUpward: S = A^T P is
// bounded above by up(A^T P) and below by -up((-A)^T P) (different operands, so the compiler
// cannot merge the two products).
void lyapunov_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) {
  const Eigen::MatrixXd negA = -A;
  memory_barrier();
  Eigen::MatrixXd s_up(A.rows(), A.cols()), s_neg(A.rows(), A.cols());
  s_up.noalias() = A.transpose() * P;      // >= S
  s_neg.noalias() = negA.transpose() * P;  // >= -S
  memory_barrier();
  hi = s_neg + s_neg.transpose();             // >= -(S + S^T) = Q
  const Eigen::MatrixXd m_up = s_up + s_up.transpose();  // >= S + S^T
  memory_barrier();
  lo = -m_up;  // <= Q
}

}  // namespace

HurwitzProof prove_hurwitz(const Eigen::MatrixXd& A_in) {
  if (A_in.rows() != A_in.cols() || A_in.rows() < 1)
    throw std::invalid_argument(
        fmt::format("prove_hurwitz: expected a square matrix of size >= 1, got {} x {}", A_in.rows(), A_in.cols()));
  if (!A_in.allFinite()) throw std::invalid_argument("prove_hurwitz: expected finite entries (no NaN or infinity)");
  const Eigen::Index n = A_in.rows();
  HurwitzProof out;
  out.abscissa_estimate = std::numeric_limits<double>::quiet_NaN();
  if (n > kHurwitzMaxDim) {
    out.reason = fmt::format("the matrix is {} x {}, larger than the {} x {} the proof handles", n, n, kHurwitzMaxDim,
                             kHurwitzMaxDim);
    return out;
  }
  const Eigen::MatrixXd B = balanced(A_in);
  const Eigen::MatrixXd A = scaled(B);
  const double unscale = B.cwiseAbs().maxCoeff() / std::max(A.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());

  const Eigen::ComplexSchur<Eigen::MatrixXd> schur(A);
  if (schur.info() == Eigen::Success) out.abscissa_estimate = schur.matrixT().diagonal().real().maxCoeff() * unscale;
  if (auto why = refutation(A)) {
    out.status = HurwitzStatus::Refuted;
    out.reason = *why;
    return out;
  }
  if (schur.info() != Eigen::Success) {
    out.reason = "the Schur decomposition (for the Lyapunov equation) did not converge";
    return out;
  }
  if (!(schur.matrixT().diagonal().real().maxCoeff() < 0)) {
    out.reason = "a floating-point eigenvalue has real part >= 0, so no Lyapunov certificate was sought";
    return out;
  }
  const Eigen::MatrixXcd& U = schur.matrixU();
  const auto X = triangular_lyapunov(schur.matrixT(), -Eigen::MatrixXcd::Identity(n, n));
  if (!X) {
    out.reason = "the Lyapunov equation A^T P + P A = -I is numerically singular";
    return out;
  }
  Eigen::MatrixXd P = (U * *X * U.adjoint()).real();
  P = (0.5 * (P + P.transpose())).eval();
  if (!P.allFinite()) {
    out.reason = "the solution P of A^T P + P A = -I overflows";
    return out;
  }
  Eigen::Index bad_p, bad_q;
  {
    RoundUpward up;
    bad_p = interval_cholesky(P, P);
    Eigen::MatrixXd lo, hi;
    lyapunov_residual(A, P, lo, hi);
    bad_q = bad_p >= 0 ? -1 : interval_cholesky(lo, hi);
    memory_barrier();
  }
  if (bad_p >= 0) {
    out.reason = fmt::format(
        "the numerical solution P of A^T P + P A = -I could not be verified positive definite (interval Cholesky pivot {})",
        bad_p);
    return out;
  }
  if (bad_q >= 0) {
    out.reason = fmt::format(
        "-(A^T P + P A) could not be verified positive definite for the numerical Lyapunov solution P (interval Cholesky "
        "pivot {}): A is too close to marginal stability or too ill-conditioned",
        bad_q);
    return out;
  }
  out.status = HurwitzStatus::Proven;
  out.reason = "a Lyapunov certificate P (P > 0, A^T P + P A < 0) was verified with outward rounding";
  return out;
}

std::string hurwitz_failure_message(const HurwitzProof& proof) {
  const std::string estimate = std::isnan(proof.abscissa_estimate)
                                   ? std::string("no eigenvalue estimate")
                                   : fmt::format("floating-point estimate of the spectral abscissa {}", proof.abscissa_estimate);
  switch (proof.status) {
    case HurwitzStatus::Refuted: return fmt::format("it is not Hurwitz: {} ({})", proof.reason, estimate);
    case HurwitzStatus::NotProven:
      return fmt::format("it could not be proven Hurwitz: {} ({}, not a bound)", proof.reason, estimate);
    case HurwitzStatus::Proven: break;
  }
  return "it is Hurwitz";
}

}  // namespace switchyard::reach
