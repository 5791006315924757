// lqr and place_poles against closed forms, the Riccati residual and the placed spectrum.

#include <doctest/doctest.h>

#include <switchyard/model.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

namespace sm = switchyard::model;

Eigen::MatrixXd random_matrix(Eigen::Index r, Eigen::Index c, std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd M(r, c);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = N(rng);
  return M;
}

bool close_spectra(std::vector<std::complex<double>> a, std::vector<std::complex<double>> b, double tol) {
  auto key = [](const std::complex<double>& x, const std::complex<double>& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  };
  // Greedy matching: each a_i to the nearest unused b_j.
  std::vector<bool> used(b.size(), false);
  std::sort(a.begin(), a.end(), key);
  for (const auto& x : a) {
    double best = INFINITY;
    std::size_t bj = 0;
    for (std::size_t j = 0; j < b.size(); ++j)
      if (!used[j] && std::abs(b[j] - x) < best) best = std::abs(b[j] - x), bj = j;
    if (best > tol * std::max(1.0, std::abs(x))) return false;
    used[bj] = true;
  }
  return true;
}

}  // namespace

TEST_CASE("lqr: the double integrator has the closed form P = [[sqrt 3, 1], [1, sqrt 3]], K = [1, sqrt 3]") {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const sm::LqrResult r = sm::lqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  const double s3 = std::sqrt(3.0);
  CHECK(r.P(0, 0) == doctest::Approx(s3).epsilon(1e-13));
  CHECK(r.P(0, 1) == doctest::Approx(1.0).epsilon(1e-13));
  CHECK(r.P(1, 0) == doctest::Approx(1.0).epsilon(1e-13));
  CHECK(r.P(1, 1) == doctest::Approx(s3).epsilon(1e-13));
  CHECK(r.K(0, 0) == doctest::Approx(1.0).epsilon(1e-13));
  CHECK(r.K(0, 1) == doctest::Approx(s3).epsilon(1e-13));
  CHECK(r.relative_residual < 1e-14);
  CHECK(r.closed_loop.proven());
}

TEST_CASE("lqr: scalar plants match p = (a r + sqrt(a^2 r^2 + b^2 q r)) / b^2, stable and unstable a") {
  for (double a : {-3.0, -0.5, 0.0, 0.7, 4.0})
    for (double b : {0.3, 1.0, 5.0})
      for (double q : {0.0, 1.0, 10.0}) {
        const double rr = 2.0;
        if (q == 0.0 && a == 0.0) continue;  // Hamiltonian eigenvalues 0: no stabilising solution
        CAPTURE(a);
        CAPTURE(b);
        CAPTURE(q);
        const sm::LqrResult res = sm::lqr(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                                          Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, rr));
        const double p = (a * rr + std::sqrt(a * a * rr * rr + b * b * q * rr)) / (b * b);
        CHECK(res.P(0, 0) == doctest::Approx(p).epsilon(1e-12).scale(1.0));
        CHECK(res.closed_loop.proven());
      }
}

TEST_CASE("lqr: random plants up to 8 states and 3 inputs: small Riccati residual, P symmetric positive semidefinite, closed loop proven Hurwitz") {
  std::mt19937_64 rng(19);
  int cases = 0;
  double worst = 0;
  for (Eigen::Index n = 1; n <= 8; ++n)
    for (Eigen::Index m = 1; m <= std::min<Eigen::Index>(3, n); ++m)
      for (int rep = 0; rep < 3; ++rep) {
        const Eigen::MatrixXd A = random_matrix(n, n, rng);
        const Eigen::MatrixXd B = random_matrix(n, m, rng);
        const Eigen::MatrixXd Cq = random_matrix(n, n, rng);
        const Eigen::MatrixXd Q = Cq.transpose() * Cq + 0.1 * Eigen::MatrixXd::Identity(n, n);
        const Eigen::MatrixXd Cr = random_matrix(m, m, rng);
        Eigen::MatrixXd R = Cr.transpose() * Cr + Eigen::MatrixXd::Identity(m, m);
        R = (0.5 * (R + R.transpose())).eval();
        const Eigen::MatrixXd Qs = 0.5 * (Q + Q.transpose());
        CAPTURE(n);
        CAPTURE(m);
        CAPTURE(rep);
        const sm::LqrResult res = sm::lqr(A, B, Qs, R);
        CHECK(res.relative_residual < 1e-9);
        CHECK((res.P - res.P.transpose()).norm() == 0.0);
        CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(res.P).eigenvalues().minCoeff() > -1e-9);
        CHECK(res.closed_loop.proven());
        worst = std::max(worst, res.relative_residual);
        ++cases;
      }
  MESSAGE("lqr: " << cases << " random plants, worst relative Riccati residual " << worst);
}

TEST_CASE("lqr: an unstabilisable plant and bad weights are refused") {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1, 0, 0, -1;
  B << 0, 1;  // the unstable mode x1' = x1 has no input
  CHECK_THROWS_AS((void)sm::lqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)), std::invalid_argument);
  Eigen::MatrixXd B2(2, 1);
  B2 << 1, 1;
  CHECK_THROWS_AS((void)sm::lqr(A, B2, -Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)), std::invalid_argument);
  CHECK_THROWS_AS((void)sm::lqr(A, B2, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(1, 1)), std::invalid_argument);
  CHECK_THROWS_AS((void)sm::lqr(A, B2, Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(1, 1)), std::invalid_argument);
}

TEST_CASE("place_poles: the double integrator with poles -1, -1 gets K = [1, 2] (the example's hold mode)") {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const Eigen::MatrixXd K = sm::place_poles(A, B, {-1.0, -1.0});
  CHECK(K(0, 0) == 1.0);
  CHECK(K(0, 1) == 2.0);
}

TEST_CASE("place_poles: random controllable single-input plants up to 6 states get the requested spectrum") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.5, 3.0);
  int cases = 0;
  for (Eigen::Index n = 1; n <= 6; ++n)
    for (int rep = 0; rep < 5; ++rep) {
      const Eigen::MatrixXd A = random_matrix(n, n, rng);
      const Eigen::MatrixXd B = random_matrix(n, 1, rng);
      std::vector<std::complex<double>> poles;
      while (static_cast<Eigen::Index>(poles.size()) + 2 <= n && rep % 2 == 0) {
        const std::complex<double> p(-U(rng), U(rng));
        poles.push_back(p);
        poles.push_back(std::conj(p));
      }
      while (static_cast<Eigen::Index>(poles.size()) < n) poles.emplace_back(-U(rng), 0.0);
      CAPTURE(n);
      CAPTURE(rep);
      const Eigen::MatrixXd K = sm::place_poles(A, B, poles);
      const Eigen::EigenSolver<Eigen::MatrixXd> es(A - B * K);
      std::vector<std::complex<double>> got(es.eigenvalues().data(), es.eigenvalues().data() + n);
      CHECK(close_spectra(poles, got, 1e-6));
      ++cases;
    }
  CHECK(cases == 30);
}

TEST_CASE("place_poles: refused for several inputs, an uncontrollable plant, unpaired complex poles") {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1, 0, 0, -1;
  B << 0, 1;
  CHECK_THROWS_AS((void)sm::place_poles(A, B, {-1.0, -2.0}), std::invalid_argument);  // x1 has no input
  B << 1, 1;
  CHECK_THROWS_AS((void)sm::place_poles(A, B, {{-1.0, 1.0}, {-1.0, 2.0}}), std::invalid_argument);
  CHECK_THROWS_AS((void)sm::place_poles(A, Eigen::MatrixXd::Identity(2, 2), {-1.0, -2.0}), std::invalid_argument);
  CHECK_THROWS_AS((void)sm::place_poles(A, B, {-1.0}), std::invalid_argument);
}

TEST_CASE("solve_lyapunov: residual of random Hurwitz matrices") {
  std::mt19937_64 rng(3);
  for (Eigen::Index n = 1; n <= 10; ++n) {
    Eigen::MatrixXd A = random_matrix(n, n, rng);
    const double shift = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff() + 0.5;
    A -= shift * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd X = sm::solve_lyapunov(A, C);
    CHECK((A.transpose() * X + X * A + C).norm() < 1e-10 * std::max(1.0, X.norm()));
  }
}
