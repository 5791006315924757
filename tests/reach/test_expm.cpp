#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include <unsupported/Eigen/MatrixFunctions>

#include "helpers.hpp"

using namespace reach_test;

namespace {
using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

// Independent reference in long double: Eigen's Padé-based matrix exponential.
MatL ref_exp(const Eigen::MatrixXd& A, double t) {
  MatL X = A.cast<long double>() * static_cast<long double>(t);
  return X.exp();
}

Eigen::MatrixXd random_stable(std::mt19937_64& rng, Eigen::Index k) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd R(k, k);
  for (Eigen::Index i = 0; i < R.size(); ++i) R.data()[i] = N(rng);
  const double shift = Eigen::EigenSolver<Eigen::MatrixXd>(R, false).eigenvalues().real().maxCoeff();
  return R - (shift + 0.1 + std::uniform_real_distribution<double>(0, 2)(rng)) * Eigen::MatrixXd::Identity(k, k);
}

bool encloses(const MatrixEnclosure& e, const MatL& ref) {
  for (Eigen::Index i = 0; i < ref.rows(); ++i)
    for (Eigen::Index j = 0; j < ref.cols(); ++j) {
      const long double d = std::abs(ref(i, j) - static_cast<long double>(e.mid(i, j)));
      // The reference itself is accurate to ~1e-17 relative in long double.
      if (d > static_cast<long double>(e.rad(i, j)) + 1e-17L * (1 + std::abs(ref(i, j)))) return false;
    }
  return true;
}
}  // namespace

TEST_CASE("expm enclosure contains a long-double reference on random stable systems") {
  std::mt19937_64 rng(7);
  int checked = 0;
  for (Eigen::Index k : {1, 2, 3, 6, 8}) {
    for (int rep = 0; rep < 20; ++rep) {
      const Eigen::MatrixXd A = random_stable(rng, k);
      for (double t : {0.0, 0.01, 0.05, 0.7, 3.0}) {
        const auto e = expm_enclosure(A, t);
        const MatL ref = ref_exp(A, t);
        CHECK(encloses(e, ref));
        CHECK(e.rad.maxCoeff() < 1e-11 * (1 + e.mid.cwiseAbs().maxCoeff()));
        const auto ei = expm_and_integral(A, t);
        CHECK(encloses(ei.phi, ref));
        // Γ = A^{-1}(e^{At} − I)
        const MatL AL = A.cast<long double>();
        const MatL G = AL.fullPivLu().solve(ref - MatL::Identity(k, k));
        CHECK(encloses(ei.gamma, G));
        ++checked;
      }
    }
  }
  MESSAGE("expm enclosures checked: " << checked);
  // A shifted mid breaks the enclosure: the test can fail.
  const Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(2, 2);
  auto e = expm_enclosure(A, 1.0);
  e.mid(0, 0) += 1e-9;
  CHECK_FALSE(encloses(e, ref_exp(A, 1.0)));
}

TEST_CASE("abs_exp_remainders bound e^{|A|t} - I and e^{|A|t} - I - |A|t") {
  std::mt19937_64 rng(9);
  for (int rep = 0; rep < 20; ++rep) {
    const Eigen::MatrixXd A = random_stable(rng, 5);
    const double t = 0.05;
    const auto [F1, F2] = abs_exp_remainders(A, t);
    const MatL E = ref_exp(A.cwiseAbs(), t);
    const MatL I = MatL::Identity(5, 5);
    const MatL absA = A.cwiseAbs().cast<long double>() * static_cast<long double>(t);
    CHECK(((E - I).array() <= F1.cast<long double>().array() + 1e-18L).all());
    CHECK(((E - I - absA).array() <= F2.cast<long double>().array() + 1e-18L).all());
    CHECK(((F2.cast<long double>() - (E - I - absA)).array() <= 1e-12L).all());
  }
}

TEST_CASE("expm bad input") {
  CHECK_THROWS_AS(expm_enclosure(Eigen::MatrixXd::Zero(2, 3), 1.0), std::invalid_argument);
  CHECK_THROWS_AS(expm_enclosure(Eigen::MatrixXd::Identity(2, 2), -1.0), std::invalid_argument);
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(2, 2);
  N(0, 1) = std::nan("");
  CHECK_THROWS_AS(expm_enclosure(N, 1.0), std::invalid_argument);
}
