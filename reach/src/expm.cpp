#include <switchyard/reach/expm.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include <switchyard/sets/interval.hpp>

namespace switchyard::reach {
namespace {

using UI = switchyard::UpwardInterval;

// A dense interval matrix, row-major. All arithmetic on it must run inside a RoundUpward guard.
struct IMat {
  Eigen::Index n = 0;
  Eigen::Index m = 0;
  std::vector<UI> a;
  IMat(Eigen::Index rows, Eigen::Index cols) : n(rows), m(cols), a(static_cast<std::size_t>(rows * cols), UI(0.0)) {}
  UI& operator()(Eigen::Index i, Eigen::Index j) { return a[static_cast<std::size_t>(i * m + j)]; }
  const UI& operator()(Eigen::Index i, Eigen::Index j) const { return a[static_cast<std::size_t>(i * m + j)]; }
};

IMat mul(const IMat& x, const IMat& y) {
  IMat z(x.n, y.m);
  for (Eigen::Index i = 0; i < x.n; ++i)
    for (Eigen::Index l = 0; l < x.m; ++l) {
      const UI& xil = x(i, l);
      if (boost::numeric::lower(xil) == 0.0 && boost::numeric::upper(xil) == 0.0) continue;
      for (Eigen::Index j = 0; j < y.m; ++j) z(i, j) += xil * y(l, j);
    }
  return z;
}

// Upper bound of the infinity norm (largest absolute row sum).
double norm_inf_upper(const IMat& x) {
  double best = 0.0;
  for (Eigen::Index i = 0; i < x.n; ++i) {
    double s = 0.0;
    for (Eigen::Index j = 0; j < x.m; ++j) s += boost::numeric::norm(x(i, j));  // upward
    best = std::max(best, s);
  }
  return best;
}

MatrixEnclosure to_enclosure(const IMat& x) {
  MatrixEnclosure e{Eigen::MatrixXd(x.n, x.m), Eigen::MatrixXd(x.n, x.m)};
  for (Eigen::Index i = 0; i < x.n; ++i)
    for (Eigen::Index j = 0; j < x.m; ++j) {
      const double lo = boost::numeric::lower(x(i, j));
      const double hi = boost::numeric::upper(x(i, j));
      const double mid = lo + (hi - lo) * 0.5;
      e.mid(i, j) = mid;
      e.rad(i, j) = std::max(hi - mid, mid - lo);  // upward: an upper bound of both distances
    }
  return e;
}

void check_input(const Eigen::MatrixXd& A, double t, const char* who) {
  if (A.rows() != A.cols() || A.rows() == 0)
    throw std::invalid_argument(fmt::format("{}: expected a non-empty square matrix, got {}x{}", who, A.rows(), A.cols()));
  if (!A.allFinite()) throw std::invalid_argument(fmt::format("{}: the matrix has NaN or infinite entries", who));
  if (!std::isfinite(t) || t < 0) throw std::invalid_argument(fmt::format("{}: expected a finite t >= 0, got {}", who, t));
}

// Interval enclosure of e^{X} for X = A t (computed in intervals), inside RoundUpward.
IMat expm_interval(const Eigen::MatrixXd& A, double t) {
  const Eigen::Index n = A.rows();
  IMat X(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) X(i, j) = UI(A(i, j)) * UI(t);
  const double nrm = norm_inf_upper(X);
  int s = 0;
  if (nrm > 0.5) s = static_cast<int>(std::ceil(std::log2(nrm / 0.5))) + 1;
  if (s > 1000) throw std::invalid_argument("expm_enclosure: ||A t|| is too large");
  const double scale = std::ldexp(1.0, -s);  // exact power of two
  for (auto& v : X.a) v = v * UI(scale);
  const double ny = norm_inf_upper(X);  // <= 1/2 up to rounding
  constexpr int N = 18;
  // Horner: T = I + X/1 (I + X/2 (I + ... (I + X/N)))
  IMat T(n, n);
  for (Eigen::Index i = 0; i < n; ++i) T(i, i) = UI(1.0);
  for (int j = N; j >= 1; --j) {
    IMat P = mul(X, T);
    const UI dj(static_cast<double>(j));
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b) P(a, b) = P(a, b) / dj + (a == b ? UI(1.0) : UI(0.0));
    T = std::move(P);
  }
  // Remainder: sum_{j > N} ||X||^j / j! <= ||X||^{N+1}/(N+1)! / (1 - ||X||/(N+2)).
  double num = 1.0;
  for (int j = 1; j <= N + 1; ++j) num = num * ny / static_cast<double>(j);  // upward
  const double den_lo = -((ny / static_cast<double>(N + 2)) - 1.0);            // lower bound of 1 - ny/(N+2)
  if (!(den_lo > 0)) throw std::logic_error("expm_enclosure: scaling failed");
  const double rem = num / den_lo;
  for (auto& v : T.a) v = v + UI(-rem, rem);
  for (int q = 0; q < s; ++q) T = mul(T, T);
  return T;
}

}  // namespace

bool MatrixEnclosure::encloses(const Eigen::MatrixXd& m, double slack) const {
  if (m.rows() != mid.rows() || m.cols() != mid.cols()) return false;
  return ((m - mid).cwiseAbs().array() <= rad.array() * (1.0 + slack) + slack * m.cwiseAbs().array()).all();
}

MatrixEnclosure expm_enclosure(const Eigen::MatrixXd& A, double t) {
  check_input(A, t, "expm_enclosure");
  RoundUpward guard;
  return to_enclosure(expm_interval(A, t));
}

ExpAndIntegral expm_and_integral(const Eigen::MatrixXd& A, double t) {
  check_input(A, t, "expm_and_integral");
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  aug.topLeftCorner(n, n) = A;
  aug.topRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n);
  RoundUpward guard;
  const MatrixEnclosure e = to_enclosure(expm_interval(aug, t));
  return {MatrixEnclosure{e.mid.topLeftCorner(n, n), e.rad.topLeftCorner(n, n)},
          MatrixEnclosure{e.mid.topRightCorner(n, n), e.rad.topRightCorner(n, n)}};
}

std::pair<Eigen::MatrixXd, Eigen::MatrixXd> abs_exp_remainders(const Eigen::MatrixXd& A, double t) {
  check_input(A, t, "abs_exp_remainders");
  const Eigen::Index n = A.rows();
  RoundUpward guard;
  // X = |A| t (upper bounds); every term below is nonnegative, so upward rounding bounds it.
  Eigen::MatrixXd X = A.cwiseAbs() * t;
  double nx = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) s += X(i, j);
    nx = std::max(nx, s);
  }
  Eigen::MatrixXd term = X;
  Eigen::MatrixXd sum2 = Eigen::MatrixXd::Zero(n, n);
  double tnorm = nx;  // upper bound of ||X^j / j!||
  int j = 1;
  const int jmax = 400;
  while (true) {
    ++j;
    Eigen::MatrixXd next = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index l = 0; l < n; ++l)
        for (Eigen::Index b = 0; b < n; ++b) next(a, b) += term(a, l) * X(l, b);
    next /= static_cast<double>(j);
    term = std::move(next);
    sum2 += term;
    tnorm = tnorm * nx / static_cast<double>(j);
    if ((tnorm < 1e-30 && static_cast<double>(j) > 2 * nx) || j >= jmax) break;
  }
  if (!(nx < static_cast<double>(j + 2))) throw std::invalid_argument("abs_exp_remainders: ||A t|| too large");
  // Tail beyond j: ||X||^{j+1}/(j+1)! / (1 - ||X||/(j+2)).
  double num = 1.0;
  for (int q = 1; q <= j + 1; ++q) num = num * nx / static_cast<double>(q);
  const double den_lo = -((nx / static_cast<double>(j + 2)) - 1.0);
  const double rem = num / den_lo;
  sum2.array() += rem;
  Eigen::MatrixXd sum1 = sum2 + X;
  return {sum1, sum2};
}

}  // namespace switchyard::reach
