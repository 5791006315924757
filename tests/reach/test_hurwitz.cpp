// prove_hurwitz against independent oracles: integer matrices whose characteristic polynomial
// is computed exactly (Faddeev-LeVerrier in 128-bit integers) and classified by the Hurwitz
// determinants, exact similarity transforms of known spectra (unimodular integer similarities,
// permutations, powers of two), Gershgorin discs, and block-triangular matrices.

#include <doctest/doctest.h>

#include <switchyard/reach/hurwitz.hpp>

#include <Eigen/Dense>

#include <chrono>
#include <initializer_list>
#include <cmath>
#include <random>
#include <vector>

using switchyard::reach::HurwitzStatus;
using switchyard::reach::prove_hurwitz;
__extension__ typedef __int128 I128;  // GCC extension: exact integer arithmetic for the oracle

namespace {

// Exact characteristic polynomial det(sI - A) = s^n + c[1] s^(n-1) + ... + c[n] of an integer
// matrix (Faddeev-LeVerrier: M_k = A M_{k-1} + c_{k-1} I, c_k = -tr(A M_k) / k, exact).
std::vector<I128> char_poly(const std::vector<std::vector<I128>>& A) {
  const std::size_t n = A.size();
  std::vector<I128> c(n + 1, 0);
  c[0] = 1;
  std::vector<std::vector<I128>> M(n, std::vector<I128>(n, 0)), AM(n, std::vector<I128>(n, 0));
  for (std::size_t k = 1; k <= n; ++k) {
    for (std::size_t i = 0; i < n; ++i) M[i][i] += c[k - 1];  // M_k = A M_{k-1} + c_{k-1} I (M holds A M_{k-1})
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        I128 s = 0;
        for (std::size_t l = 0; l < n; ++l) s += A[i][l] * M[l][j];
        AM[i][j] = s;
      }
    I128 tr = 0;
    for (std::size_t i = 0; i < n; ++i) tr += AM[i][i];
    c[k] = -tr / static_cast<I128>(k);
    M = AM;
  }
  return c;
}

I128 det_exact(std::vector<std::vector<I128>> a) {  // Bareiss, exact for integers
  const std::size_t n = a.size();
  I128 prev = 1;
  int sign = 1;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (a[k][k] == 0) {
      std::size_t p = k + 1;
      while (p < n && a[p][k] == 0) ++p;
      if (p == n) return 0;
      std::swap(a[p], a[k]);
      sign = -sign;
    }
    for (std::size_t i = k + 1; i < n; ++i)
      for (std::size_t j = k + 1; j < n; ++j) a[i][j] = (a[i][j] * a[k][k] - a[i][k] * a[k][j]) / prev;
    prev = a[k][k];
  }
  return sign * a[n - 1][n - 1];
}

// Hurwitz criterion for the monic s^n + c1 s^(n-1) + ... + cn: every leading principal minor of
// the Hurwitz matrix H (H_ij = c_{2(j+1)-(i+1)}, c_0 = 1, 0 outside [0, n]) is positive.
bool hurwitz_poly(const std::vector<I128>& c) {
  const std::size_t n = c.size() - 1;
  auto coef = [&](long k) -> I128 { return (k < 0 || k > static_cast<long>(n)) ? 0 : c[static_cast<std::size_t>(k)]; };
  for (std::size_t k = 1; k <= n; ++k) {
    std::vector<std::vector<I128>> H(k, std::vector<I128>(k));
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < k; ++j) H[i][j] = coef(2 * static_cast<long>(j + 1) - static_cast<long>(i + 1));
    if (det_exact(H) <= 0) return false;
  }
  return true;
}

Eigen::MatrixXd to_double(const std::vector<std::vector<I128>>& A) {
  const auto n = static_cast<Eigen::Index>(A.size());
  Eigen::MatrixXd M(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) M(i, j) = static_cast<double>(A[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
  return M;
}

// D^{-1} A D for D = diag(2^e) (exact while no entry leaves the double range).
Eigen::MatrixXd pow2_similarity(const Eigen::MatrixXd& A, const std::vector<int>& e) {
  Eigen::MatrixXd B = A;
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < A.cols(); ++j)
      B(i, j) = std::ldexp(A(i, j), e[static_cast<std::size_t>(j)] - e[static_cast<std::size_t>(i)]);
  return B;
}

struct Tally {
  int hurwitz = 0, proven = 0, not_hurwitz = 0, refuted = 0;
};

// One random integer matrix (n <= 5, entries in [-r, r], diagonal shifted by -shift), checked
// against the exact oracle, also after an exact power-of-two similarity and scaling.
void integer_case(std::mt19937_64& rng, Tally& t) {
  const std::size_t n = 1 + rng() % 5;
  const int r = 1 + static_cast<int>(rng() % 9);
  const int shift = static_cast<int>(rng() % 12);
  std::uniform_int_distribution<int> d(-r, r);
  std::vector<std::vector<I128>> A(n, std::vector<I128>(n));
  for (auto& row : A)
    for (auto& x : row) x = d(rng);
  for (std::size_t i = 0; i < n; ++i) A[i][i] -= shift;
  const bool truth = hurwitz_poly(char_poly(A));
  std::vector<int> e(n);
  for (auto& x : e) x = static_cast<int>(rng() % 121) - 60;
  const int scale = static_cast<int>(rng() % 1001) - 500;
  Eigen::MatrixXd M = pow2_similarity(to_double(A), e);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = std::ldexp(M.data()[i], scale);
  const auto p = prove_hurwitz(M);
  if (truth) {
    ++t.hurwitz;
    t.proven += p.proven();
    REQUIRE(p.status != HurwitzStatus::Refuted);
  } else {
    ++t.not_hurwitz;
    t.refuted += p.status == HurwitzStatus::Refuted;
    INFO("n = ", n, " reason: ", p.reason);
    REQUIRE(p.status != HurwitzStatus::Proven);
  }
}

// Exact similarity with a unimodular integer S = L U (unit triangular, small entries), so that
// S J S^{-1} is an integer matrix with the spectrum of J.
Eigen::MatrixXd unimodular_similarity(const Eigen::MatrixXd& J, std::mt19937_64& rng) {
  const Eigen::Index n = J.rows();
  Eigen::MatrixXd L = Eigen::MatrixXd::Identity(n, n), U = Eigen::MatrixXd::Identity(n, n);
  std::uniform_int_distribution<int> d(-2, 2);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < i; ++j) L(i, j) = d(rng), U(j, i) = d(rng);
  // Inverses of unit triangular integer matrices are integer; the products are exact (small).
  const Eigen::MatrixXd S = L * U;
  const Eigen::MatrixXd Sinv = U.triangularView<Eigen::UnitUpper>().solve(
      Eigen::MatrixXd(L.triangularView<Eigen::UnitLower>().solve(Eigen::MatrixXd::Identity(n, n))));
  const Eigen::MatrixXd A = S * J * Sinv;
  REQUIRE((A.array() == A.array().round()).all());
  REQUIRE(((S * Sinv).array() == Eigen::MatrixXd::Identity(n, n).array()).all());
  return A;
}

}  // namespace

TEST_CASE("prove_hurwitz: the examples of issue 17") {
  Eigen::MatrixXd a(2, 2);
  a << -1, 1e16, 2e-16, -1;  // eigenvalues -1 ± sqrt(2 (1 + 1e-16...)): +0.414 > 0
  const auto p = prove_hurwitz(a);
  CHECK(p.status == HurwitzStatus::Refuted);
  CHECK(p.reason.find("det") != std::string::npos);
  CHECK(switchyard::reach::hurwitz_failure_message(p).find("it is not Hurwitz") != std::string::npos);
  CHECK(prove_hurwitz(Eigen::MatrixXd::Constant(1, 1, -1e-308)).proven());
  CHECK(prove_hurwitz(Eigen::MatrixXd::Constant(1, 1, -4.9406564584124654e-324)).proven());  // the least denormal
  CHECK(prove_hurwitz(Eigen::MatrixXd::Constant(1, 1, -1e308)).proven());
  CHECK(prove_hurwitz(Eigen::MatrixXd::Constant(1, 1, 0.0)).status == HurwitzStatus::Refuted);
  CHECK(prove_hurwitz(Eigen::MatrixXd::Constant(1, 1, -0.0)).status == HurwitzStatus::Refuted);
  CHECK(prove_hurwitz(Eigen::MatrixXd::Constant(1, 1, 4.9e-324)).status == HurwitzStatus::Refuted);
  CHECK(prove_hurwitz(Eigen::MatrixXd::Zero(4, 4)).status == HurwitzStatus::Refuted);
  // The same family with the product of the off-diagonal entries just below and above 1.
  for (double off : {0.5, 0.99, 0.999999, 1.0, 1.000001, 2.0}) {
    Eigen::MatrixXd b(2, 2);
    b << -1, 1e16, off * 1e-16, -1;  // eigenvalues -1 ± sqrt(off) (up to the rounding of off * 1e-16)
    const auto q = prove_hurwitz(b);
    if (off * 1e-16 * 1e16 >= 1.0) CHECK(q.status != HurwitzStatus::Proven);
    if (off < 0.999) CHECK(q.proven());
  }
}

TEST_CASE("prove_hurwitz: bad input") {
  CHECK_THROWS_AS(prove_hurwitz(Eigen::MatrixXd(0, 0)), std::invalid_argument);
  CHECK_THROWS_AS(prove_hurwitz(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  Eigen::MatrixXd a = -Eigen::MatrixXd::Identity(2, 2);
  a(0, 1) = std::nan("");
  CHECK_THROWS_AS(prove_hurwitz(a), std::invalid_argument);
  a(0, 1) = -INFINITY;
  CHECK_THROWS_AS(prove_hurwitz(a), std::invalid_argument);
  const auto big = prove_hurwitz(-Eigen::MatrixXd::Identity(switchyard::reach::kHurwitzMaxDim + 1, switchyard::reach::kHurwitzMaxDim + 1));
  CHECK(big.status == HurwitzStatus::NotProven);
  CHECK(big.reason.find("larger") != std::string::npos);
}

TEST_CASE("prove_hurwitz: near-marginal rotations and Jordan blocks") {
  for (double eps : {1.0, 1e-3, 1e-6, 1e-9}) {
    Eigen::MatrixXd r(2, 2);
    r << -eps, 1, -1, -eps;  // eigenvalues -eps ± i
    CHECK(prove_hurwitz(r).proven());
    CHECK(prove_hurwitz(-r.transpose() * -1.0).proven());
    r(0, 0) = r(1, 1) = eps;  // +eps ± i
    CHECK(prove_hurwitz(r).status == HurwitzStatus::Refuted);
    r(0, 0) = r(1, 1) = 0;  // ± i
    CHECK(prove_hurwitz(r).status == HurwitzStatus::Refuted);
    r(0, 0) = -eps, r(1, 1) = eps;  // trace 0: ±sqrt(eps^2 - 1)
    CHECK(prove_hurwitz(r).status == HurwitzStatus::Refuted);
  }
  for (Eigen::Index n : {2, 5, 10, 20}) {
    for (double off : {1.0, 1e3, 1e8}) {
      Eigen::MatrixXd j = -Eigen::MatrixXd::Identity(n, n);
      for (Eigen::Index i = 0; i + 1 < n; ++i) j(i, i + 1) = off;  // Jordan-like, eigenvalue -1 (n-fold)
      INFO("n = ", n, " off = ", off);
      // Strongly non-normal blocks (-I + off N, n >= 5, off >= 1e3: the Lyapunov solution has a
      // condition number near off^(2(n-1))) are beyond the certificate: only soundness there.
      if (off == 1.0 || n == 2) CHECK(prove_hurwitz(j).proven());
      CHECK(prove_hurwitz(j).status != HurwitzStatus::Refuted);
      j(n - 1, n - 1) = 1e-3;  // one eigenvalue +1e-3 (triangular)
      CHECK(!prove_hurwitz(j).proven());
      j(n - 1, n - 1) = 0;  // one eigenvalue 0
      CHECK(!prove_hurwitz(j).proven());
    }
  }
}

TEST_CASE("prove_hurwitz: exact similarities of known spectra") {
  std::mt19937_64 rng(17);
  int proven = 0, hurwitz = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Index n = 2 + static_cast<Eigen::Index>(rng() % 5);
    // J: block diagonal of 1x1 integer eigenvalues and 2x2 blocks [[a, b], [-b, a]] (a ± ib),
    // with a Jordan coupling 1 between some neighbours; real parts in [-5, 2].
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
    int max_re = -100;
    for (Eigen::Index i = 0; i < n;) {
      const int a = static_cast<int>(rng() % 8) - 5;
      max_re = std::max(max_re, a);
      if (i + 1 < n && rng() % 2) {
        const int b = 1 + static_cast<int>(rng() % 3);
        J(i, i) = J(i + 1, i + 1) = a;
        J(i, i + 1) = b;
        J(i + 1, i) = -b;
        i += 2;
      } else {
        J(i, i) = a;
        if (i + 1 < n && rng() % 3 == 0) J(i, i + 1) = 1;
        i += 1;
      }
    }
    const Eigen::MatrixXd A = unimodular_similarity(J, rng);
    const auto p = prove_hurwitz(A);
    INFO("max real part ", max_re, ", reason: ", p.reason);
    if (max_re >= 0) {
      CHECK(p.status != HurwitzStatus::Proven);
    } else {
      ++hurwitz;
      proven += p.proven();
      CHECK(p.status != HurwitzStatus::Refuted);
    }
  }
  MESSAGE("proven ", proven, " of ", hurwitz, " Hurwitz similarity cases");
  CHECK(proven >= hurwitz * 9 / 10);
}

TEST_CASE("prove_hurwitz: random integer matrices against the exact Hurwitz criterion") {
  std::mt19937_64 rng(42);
  Tally t;
  for (int trial = 0; trial < 600; ++trial) integer_case(rng, t);
  MESSAGE("Hurwitz: ", t.hurwitz, " (proven ", t.proven, "), not Hurwitz: ", t.not_hurwitz, " (refuted ", t.refuted, ")");
  CHECK(t.hurwitz > 50);
  CHECK(t.not_hurwitz > 50);
  CHECK(t.proven >= t.hurwitz * 95 / 100);
}

namespace {
void large_cases(std::initializer_list<Eigen::Index> sizes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Eigen::Index n : sizes) {
    Eigen::MatrixXd A(n, n);
    for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = u(rng);
    // Gershgorin: a_ii = -(sum_j!=i |a_ij|) - 1/2 puts every disc in Re < -1/4 (with margin).
    for (Eigen::Index i = 0; i < n; ++i) A(i, i) = -(A.row(i).cwiseAbs().sum() - std::abs(A(i, i))) - 0.5;
    const auto t0 = std::chrono::steady_clock::now();
    const auto p = prove_hurwitz(A);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    MESSAGE("n = ", n, ": ", p.reason, " in ", s, " s");
    CHECK(p.proven());
    // Block upper triangular with an unstable 2x2 block [[0.1, 1], [-1, 0.1]] (0.1 ± i) in the
    // last rows, under a random permutation similarity (exact): never proven.
    Eigen::MatrixXd B = A;
    B.bottomLeftCorner(2, n - 2).setZero();
    B.bottomRightCorner(2, 2) << 0.1, 1, -1, 0.1;
    std::vector<Eigen::Index> perm(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<Eigen::Index>(i);
    std::shuffle(perm.begin(), perm.end(), rng);
    Eigen::MatrixXd C(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) C(i, j) = B(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(j)]);
    CHECK(!prove_hurwitz(C).proven());
  }
}
}  // namespace

TEST_CASE("prove_hurwitz: large Gershgorin-stable and block-triangular matrices") { large_cases({50, 120}); }

TEST_CASE("prove_hurwitz: 200 x 200 and 300 x 300" * doctest::test_suite("long")) { large_cases({200, 300}); }

TEST_CASE("prove_hurwitz: many random integer matrices" * doctest::test_suite("long")) {
  std::mt19937_64 rng(4242);
  Tally t;
  for (int trial = 0; trial < 20000; ++trial) integer_case(rng, t);
  MESSAGE("Hurwitz: ", t.hurwitz, " (proven ", t.proven, "), not Hurwitz: ", t.not_hurwitz, " (refuted ", t.refuted, ")");
  CHECK(t.proven >= t.hurwitz * 95 / 100);
}
