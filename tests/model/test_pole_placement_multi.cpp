// place_poles_multi against closed forms (a fully actuated plant, the double integrator, two
// decoupled double integrators), the placed spectrum by an independent eigen-solver, and the
// minimal polynomial of repeated poles by matrix powers.

#include <doctest/doctest.h>

#include <switchyard/model.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

namespace sm = switchyard::model;

Eigen::MatrixXd random_gaussian(Eigen::Index r, Eigen::Index c, std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd M(r, c);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = N(rng);
  return M;
}

// Largest distance from a requested pole to its nearest unused eigenvalue, relative.
double spectrum_error(const Eigen::MatrixXd& M, const std::vector<std::complex<double>>& poles) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(M);
  std::vector<bool> used(poles.size(), false);
  double worst = 0;
  for (const auto& p : poles) {
    double best = INFINITY;
    std::size_t bj = 0;
    for (std::size_t j = 0; j < poles.size(); ++j) {
      const double d = std::abs(es.eigenvalues()(static_cast<Eigen::Index>(j)) - p);
      if (!used[j] && d < best) best = d, bj = j;
    }
    used[bj] = true;
    worst = std::max(worst, best / std::max(1.0, std::abs(p)));
  }
  return worst;
}

}  // namespace

TEST_CASE("place_poles_multi: a fully actuated plant gets a normal closed loop (eigenvector condition near 1)") {
  // ẋ = u with B = I: K = −diag(poles) places them with orthogonal eigenvectors (cond 1), the
  // best possible; the search must come close.
  const Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3), B = Eigen::MatrixXd::Identity(3, 3);
  const std::vector<std::complex<double>> poles{-1.0, -2.0, -3.0};
  const sm::MultiPlacement p = sm::place_poles_multi(A, B, poles);
  CHECK(spectrum_error(A - B * p.K, poles) < 1e-9);
  MESSAGE("cond X: " << p.eigenvector_condition << " (first draw " << p.first_draw_condition << ")");
  CHECK(p.eigenvector_condition < 1.5);
  CHECK(p.eigenvector_condition <= p.first_draw_condition);
}

TEST_CASE("place_poles_multi: one input gives Ackermann's unique gain (double integrator, poles -1, -1: K = [1, 2])") {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const sm::MultiPlacement p = sm::place_poles_multi(A, B, {-1.0, -1.0});
  CHECK(p.K(0, 0) == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(p.K(0, 1) == doctest::Approx(2.0).epsilon(1e-9));
}

TEST_CASE("place_poles_multi: two double integrators with all four poles at -1 (two Jordan chains: (A - BK + I)^2 = 0)") {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2);
  A(0, 1) = A(2, 3) = 1.0;
  B(1, 0) = B(3, 1) = 1.0;
  const sm::MultiPlacement p = sm::place_poles_multi(A, B, {-1.0, -1.0, -1.0, -1.0});
  const Eigen::MatrixXd N = A - B * p.K + Eigen::MatrixXd::Identity(4, 4);
  // The minimal polynomial (s + 1)^2, as for the decoupled design K = [[1, 2, 0, 0], [0, 0, 1, 2]].
  CHECK((N * N).norm() < 1e-8 * (1.0 + N.norm() * N.norm()));
  CHECK(N.norm() > 0.1);  // not −I: the chains are real Jordan chains
}

TEST_CASE("place_poles_multi: random controllable plants with 2 and 3 inputs get the requested spectrum, better conditioned than one draw") {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> U(0.5, 3.0);
  int cases = 0;
  double gain = 0;
  for (Eigen::Index n = 2; n <= 8; ++n)
    for (Eigen::Index m = 2; m <= std::min<Eigen::Index>(3, n); ++m)
      for (int rep = 0; rep < 4; ++rep) {
        const Eigen::MatrixXd A = random_gaussian(n, n, rng), B = random_gaussian(n, m, rng);
        std::vector<std::complex<double>> poles;
        while (static_cast<Eigen::Index>(poles.size()) + 2 <= n && rep % 2 == 0) {
          const std::complex<double> q(-U(rng), U(rng));
          poles.push_back(q);
          poles.push_back(std::conj(q));
        }
        while (static_cast<Eigen::Index>(poles.size()) < n) poles.emplace_back(-U(rng), 0.0);
        CAPTURE(n);
        CAPTURE(m);
        CAPTURE(rep);
        const sm::MultiPlacement p = sm::place_poles_multi(A, B, poles);
        CHECK(spectrum_error(A - B * p.K, poles) < 1e-7);
        CHECK(p.eigenvector_condition <= p.first_draw_condition);
        gain += std::log10(p.first_draw_condition / p.eigenvector_condition);
        ++cases;
      }
  MESSAGE(cases << " plants; mean improvement of cond X over the first draw: a factor " << std::pow(10.0, gain / cases));
  CHECK(cases == 52);
}

TEST_CASE("place_poles_multi: a pole that is already an eigenvalue of A, and refusals") {
  // A has the eigenvalue -1, requested again: the Sylvester operator is singular; the method
  // places on A - B K0 instead.
  Eigen::MatrixXd A(2, 2), B = Eigen::MatrixXd::Identity(2, 2);
  A << -1, 0, 0, 1;
  const sm::MultiPlacement p = sm::place_poles_multi(A, B, {-1.0, -2.0});
  CHECK(spectrum_error(A - B * p.K, {-1.0, -2.0}) < 1e-9);
  Eigen::MatrixXd Bu(2, 1);
  Bu << 0, 1;
  CHECK_THROWS_WITH_AS((void)sm::place_poles_multi(A, Bu, {-1.0, -2.0}), doctest::Contains("not controllable"), std::invalid_argument);
  CHECK_THROWS_WITH_AS((void)sm::place_poles_multi(A, B, {{-1.0, 1.0}, {-1.0, 2.0}}), doctest::Contains("conjugate"), std::invalid_argument);
  CHECK_THROWS_AS((void)sm::place_poles_multi(A, B, {-1.0}), std::invalid_argument);
}
