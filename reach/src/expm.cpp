#include <switchyard/reach/expm.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include <switchyard/sets/interval.hpp>

namespace switchyard::reach {
namespace {

// A dense interval matrix, row-major, with the lower and the upper bounds in two arrays (the
// product below runs on them without branches). All arithmetic on it must run inside a
// RoundUpward guard: a lower bound is the negated upper bound of the negated expression
// (Boost's "opposite" trick, rounded_arith_opp), e.g. down(a + b) = -((-a) - b).
struct IMat {
  Eigen::Index n = 0;
  Eigen::Index m = 0;
  std::vector<double> lo, hi;
  IMat(Eigen::Index rows, Eigen::Index cols)
      : n(rows), m(cols), lo(static_cast<std::size_t>(rows * cols), 0.0), hi(lo.size(), 0.0) {}
  std::size_t at(Eigen::Index i, Eigen::Index j) const { return static_cast<std::size_t>(i * m + j); }
};

// z = x y. Each entry is the interval sum, in the order l = 0, 1, ..., of the interval products
// x(i,l) y(l,j); a product is [min, max] of the four endpoint products, rounded outward. That
// is what Boost's interval multiplication returns (its sign cases pick the extreme product,
// and rounding is monotone), computed here without its data-dependent branches, which
// mispredicted on nearly every product (the 16 x 16 exponentials of a tube set-up).
IMat mul(const IMat& x, const IMat& y) {
  IMat z(x.n, y.m);
  const Eigen::Index m = y.m;
  std::vector<double> neg_lo(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < x.n; ++i) {
    double* zh = z.hi.data() + i * m;
    // −lo accumulated upward (−0 to start, as Boost's −(−0 − ...) gives +0 for an all-zero sum).
    std::fill(neg_lo.begin(), neg_lo.end(), -0.0);
    for (Eigen::Index l = 0; l < x.m; ++l) {
      const double a = x.lo[x.at(i, l)], b = x.hi[x.at(i, l)];
      if (a == 0.0 && b == 0.0) continue;
      const double na = -a, nb = -b;
      const double* c = y.lo.data() + l * m;
      const double* d = y.hi.data() + l * m;
      for (Eigen::Index j = 0; j < m; ++j) {
        const double up = std::max(std::max(a * c[j], a * d[j]), std::max(b * c[j], b * d[j]));
        const double down_neg = std::max(std::max(na * c[j], na * d[j]), std::max(nb * c[j], nb * d[j]));
        zh[j] = zh[j] + up;
        neg_lo[static_cast<std::size_t>(j)] = neg_lo[static_cast<std::size_t>(j)] + down_neg;
      }
    }
    for (Eigen::Index j = 0; j < m; ++j) z.lo[z.at(i, j)] = -neg_lo[static_cast<std::size_t>(j)];
  }
  return z;
}

// Upper bound of the infinity norm (largest absolute row sum).
double norm_inf_upper(const IMat& x) {
  double best = 0.0;
  for (Eigen::Index i = 0; i < x.n; ++i) {
    double s = 0.0;
    for (Eigen::Index j = 0; j < x.m; ++j) s += std::max(std::abs(x.lo[x.at(i, j)]), std::abs(x.hi[x.at(i, j)]));
    best = std::max(best, s);
  }
  return best;
}

MatrixEnclosure to_enclosure(const IMat& x) {
  MatrixEnclosure e{Eigen::MatrixXd(x.n, x.m), Eigen::MatrixXd(x.n, x.m)};
  for (Eigen::Index i = 0; i < x.n; ++i)
    for (Eigen::Index j = 0; j < x.m; ++j) {
      const double lo = x.lo[x.at(i, j)];
      const double hi = x.hi[x.at(i, j)];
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
    for (Eigen::Index j = 0; j < n; ++j) {
      // [a t rounded down, a t rounded up] (t >= 0)
      X.lo[X.at(i, j)] = -((-A(i, j)) * t);
      X.hi[X.at(i, j)] = A(i, j) * t;
    }
  const double nrm = norm_inf_upper(X);
  int s = 0;
  if (nrm > 0.5) s = static_cast<int>(std::ceil(std::log2(nrm / 0.5))) + 1;
  if (s > 1000) throw std::invalid_argument("expm_enclosure: ||A t|| is too large");
  const double scale = std::ldexp(1.0, -s);  // power of two: exact unless a bound underflows
  for (auto& v : X.lo) v = -((-v) * scale);
  for (auto& v : X.hi) v *= scale;
  const double ny = norm_inf_upper(X);  // <= 1/2 up to rounding
  constexpr int N = 18;
  // Horner: T = I + X/1 (I + X/2 (I + ... (I + X/N)))
  IMat T(n, n);
  for (Eigen::Index i = 0; i < n; ++i) T.lo[T.at(i, i)] = T.hi[T.at(i, i)] = 1.0;
  for (int j = N; j >= 1; --j) {
    IMat P = mul(X, T);
    const double dj = static_cast<double>(j);
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b) {
        const double one = a == b ? 1.0 : 0.0;
        double& lo = P.lo[P.at(a, b)];
        double& hi = P.hi[P.at(a, b)];
        lo = -(((-lo) / dj) - one);  // down(down(lo / j) + one)
        hi = hi / dj + one;
      }
    T = std::move(P);
  }
  // Remainder: sum_{j > N} ||X||^j / j! <= ||X||^{N+1}/(N+1)! / (1 - ||X||/(N+2)).
  double num = 1.0;
  for (int j = 1; j <= N + 1; ++j) num = num * ny / static_cast<double>(j);  // upward
  const double den_lo = -((ny / static_cast<double>(N + 2)) - 1.0);            // lower bound of 1 - ny/(N+2)
  if (!(den_lo > 0)) throw std::logic_error("expm_enclosure: scaling failed");
  const double rem = num / den_lo;
  for (auto& v : T.lo) v = -((-v) + rem);  // down(v - rem)
  for (auto& v : T.hi) v = v + rem;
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
