// small_product: values against an exact oracle (long double products of doubles are exact,
// sums are checked against rounding bounds), the summation order, rounding, bad input.
#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/small_product.hpp>

#include <doctest/doctest.h>

#include <cfenv>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using Eigen::MatrixXd;
using switchyard::small_product;

namespace {
MatrixXd random_matrix(std::mt19937_64& rng, Eigen::Index r, Eigen::Index c) {
  std::uniform_real_distribution<double> u(-1, 1);
  MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
  return m;
}
// The same sums in the documented order, one scalar at a time.
MatrixXd ordered_product(const MatrixXd& A, const MatrixXd& B) {
  MatrixXd out(A.rows(), B.cols());
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      double s = A(i, 0) * B(0, j);
      for (Eigen::Index l = 1; l < A.cols(); ++l) s += A(i, l) * B(l, j);
      out(i, j) = s;
    }
  return out;
}
}  // namespace

TEST_CASE("small_product: the documented summation order in both rounding modes, every shape") {
  std::mt19937_64 rng(31);
  for (int rounding : {0, 1})
    for (Eigen::Index k = 1; k <= 13; ++k)
      for (Eigen::Index n : {Eigen::Index{1}, Eigen::Index{3}, Eigen::Index{8}, Eigen::Index{11}})
        for (Eigen::Index m : {Eigen::Index{1}, Eigen::Index{2}, Eigen::Index{5}, Eigen::Index{8}, Eigen::Index{13}}) {
          CAPTURE(rounding);
          CAPTURE(k);
          CAPTURE(n);
          CAPTURE(m);
          const MatrixXd A = random_matrix(rng, k, n), B = random_matrix(rng, n, m);
          MatrixXd out, expected;
          if (rounding == 1) {
            switchyard::RoundUpward up;
            CHECK(small_product(A, B, out));
            expected = ordered_product(A, B);
          } else {
            CHECK(small_product(A, B, out));
            expected = ordered_product(A, B);
          }
          // Equal values (== ignores the sign of zero, as documented).
          CHECK((out.array() == expected.array()).all());
        }
}

TEST_CASE("small_product: upward rounding gives upper bounds of the exact product") {
  std::mt19937_64 rng(32);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Index k = 1 + static_cast<Eigen::Index>(rng() % 10), n = 1 + static_cast<Eigen::Index>(rng() % 10);
    const MatrixXd A = random_matrix(rng, k, n).cwiseAbs(), B = random_matrix(rng, n, k).cwiseAbs();
    MatrixXd up_out, near_out;
    {
      switchyard::RoundUpward up;
      small_product(A, B, up_out);
    }
    small_product(A, B, near_out);
    for (Eigen::Index i = 0; i < k; ++i)
      for (Eigen::Index j = 0; j < k; ++j) {
        long double exact = 0;  // products of doubles are exact in long double; the sum of
        for (Eigen::Index l = 0; l < n; ++l)  // <= 10 of them errs by < 1e-18 relative
          exact += static_cast<long double>(A(i, l)) * static_cast<long double>(B(l, j));
        CHECK(static_cast<long double>(up_out(i, j)) >= exact * (1 - 1e-17L));
        CHECK(up_out(i, j) >= near_out(i, j));
      }
  }
}

TEST_CASE("small_product: blocks (outer stride), empty inner dimension, overflow, bad shapes") {
  std::mt19937_64 rng(33);
  const MatrixXd big = random_matrix(rng, 9, 9);
  MatrixXd out;
  CHECK(small_product(big.block(1, 2, 6, 5), big.block(0, 0, 5, 7), out));
  const MatrixXd expected = ordered_product(MatrixXd(big.block(1, 2, 6, 5)), MatrixXd(big.block(0, 0, 5, 7)));
  CHECK(out.rows() == 6);
  CHECK(out.cols() == 7);
  CHECK((out.array() == expected.array()).all());
  CHECK(small_product(MatrixXd(3, 0), MatrixXd(0, 4), out));
  CHECK(out == MatrixXd::Zero(3, 4));
  MatrixXd huge = MatrixXd::Constant(6, 2, 0.75 * std::numeric_limits<double>::max());
  CHECK_FALSE(small_product(huge, MatrixXd::Ones(2, 3), out));
  CHECK_THROWS_AS(small_product(MatrixXd::Ones(2, 3), MatrixXd::Ones(2, 3), out), std::invalid_argument);
}
