// The hot kernels behind support, interval_hull, Zonotope ⊆ Box, linear_map and reduce_order:
// the version chosen at run time (AVX where the machine has it) must give bit-identical
// results to the portable one, and both must agree with a naive long-double evaluation.

#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/linear_map.hpp>
#include <switchyard/sets/zonotope.hpp>

#include "../../sets/src/kernels.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace kernels = switchyard::detail::kernels;
using kernels::Index;

namespace {

std::vector<double> random_values(std::mt19937_64& rng, Index count) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-20, 20);
  std::vector<double> v(static_cast<std::size_t>(count));
  for (double& x : v) x = std::ldexp(u(rng), e(rng));
  return v;
}

// Equal as numbers (±0 compare equal; the kernels may differ only in the sign of a zero).
void check_same(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i] == b[i]);
}

}  // namespace

TEST_CASE("kernels: the dispatched versions agree with the portable ones bit for bit") {
  MESSAGE("AVX kernels in use: " << (kernels::using_avx() ? "yes" : "no"));
  std::mt19937_64 rng(17);
  for (Index n = 1; n <= 13; ++n) {
    for (Index m : {Index{0}, Index{1}, Index{3}, Index{4}, Index{5}, Index{8}, Index{17}, Index{41}}) {
      const auto G = random_values(rng, n * m);
      const auto d = random_values(rng, n);
      CAPTURE(n);
      CAPTURE(m);
      std::vector<double> s1(static_cast<std::size_t>(n)), s2(s1.size());
      kernels::abs_row_sums(G.data(), n, m, s1.data());
      kernels::portable::abs_row_sums(G.data(), n, m, s2.data());
      check_same(s1, s2);
      std::vector<Index> cols;
      for (Index j = 0; j < m; j += 2) cols.push_back(j);
      kernels::abs_row_sums_of(G.data(), n, cols.data(), static_cast<Index>(cols.size()), s1.data());
      kernels::portable::abs_row_sums_of(G.data(), n, cols.data(), static_cast<Index>(cols.size()), s2.data());
      check_same(s1, s2);
      CHECK(kernels::abs_dot_sum(G.data(), n, m, d.data()) == kernels::portable::abs_dot_sum(G.data(), n, m, d.data()));
      {
        switchyard::RoundUpward up;
        const double a = kernels::abs_dot_sum_upper(G.data(), n, m, d.data());
        const double b = kernels::portable::abs_dot_sum_upper(G.data(), n, m, d.data());
        CHECK(a == b);
      }
      std::vector<double> g1(static_cast<std::size_t>(m)), g2(g1.size());
      kernels::girard_scores(G.data(), n, m, g1.data());
      kernels::portable::girard_scores(G.data(), n, m, g2.data());
      check_same(g1, g2);
      for (Index k : {Index{1}, Index{4}, Index{5}, Index{6}, Index{8}, Index{9}}) {
        const auto M = random_values(rng, k * n);
        std::vector<double> o1(static_cast<std::size_t>(k * m)), o2(o1.size());
        kernels::small_gemm(M.data(), k, n, G.data(), m, o1.data());
        kernels::portable::small_gemm(M.data(), k, n, G.data(), m, o2.data());
        check_same(o1, o2);
      }
    }
  }
}

TEST_CASE("kernels: values against a naive long-double evaluation") {
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 200; ++trial) {
    const Index n = 1 + static_cast<Index>(rng() % 12), m = static_cast<Index>(rng() % 40);
    const auto G = random_values(rng, n * m);
    const auto d = random_values(rng, n);
    auto at = [&](Index i, Index j) { return static_cast<long double>(G[static_cast<std::size_t>(j * n + i)]); };
    std::vector<double> s(static_cast<std::size_t>(n));
    kernels::abs_row_sums(G.data(), n, m, s.data());
    std::vector<double> score(static_cast<std::size_t>(m));
    kernels::girard_scores(G.data(), n, m, score.data());
    long double support = 0, scale = 0;
    for (Index j = 0; j < m; ++j) {
      long double dot = 0, one = 0, inf = 0;
      for (Index i = 0; i < n; ++i) {
        dot += at(i, j) * d[static_cast<std::size_t>(i)];
        scale += std::fabs(at(i, j) * d[static_cast<std::size_t>(i)]);
        one += std::fabs(at(i, j));
        inf = std::max(inf, std::fabs(at(i, j)));
      }
      support += std::fabs(dot);
      // one − inf cancels: the tolerance is relative to the 1-norm.
      CHECK(std::fabs(static_cast<long double>(score[static_cast<std::size_t>(j)]) - (one - inf)) <= 1e-13L * one);
    }
    const long double tol = 1e-13L * (scale + 1e-300L);
    CHECK(std::fabs(kernels::abs_dot_sum(G.data(), n, m, d.data()) - support) <= tol);
    {
      switchyard::RoundUpward up;
      const double upper = kernels::abs_dot_sum_upper(G.data(), n, m, d.data());
      CHECK(static_cast<long double>(upper) >= support - tol);
    }
    for (Index i = 0; i < n; ++i) {
      long double row = 0;
      for (Index j = 0; j < m; ++j) row += std::fabs(at(i, j));
      CHECK(std::fabs(static_cast<long double>(s[static_cast<std::size_t>(i)]) - row) <= 1e-13L * (row + 1e-300L));
    }
  }
}

TEST_CASE("kernels: all_finite finds a NaN or infinity at every position") {
  const double bad[] = {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::quiet_NaN()};
  for (Index n = 0; n <= 19; ++n) {
    std::vector<double> x(static_cast<std::size_t>(n), 1.5);
    if (n > 0) x[0] = std::numeric_limits<double>::max();
    if (n > 1) x[1] = std::numeric_limits<double>::denorm_min();
    CHECK(kernels::all_finite(x.data(), n));
    CHECK(kernels::portable::all_finite(x.data(), n));
    for (Index p = 0; p < n; ++p)
      for (double b : bad) {
        std::vector<double> y = x;
        y[static_cast<std::size_t>(p)] = b;
        CHECK_FALSE(kernels::all_finite(y.data(), n));
        CHECK_FALSE(kernels::portable::all_finite(y.data(), n));
      }
  }
}

TEST_CASE("kernels: the finite check of a strided view reads only the view") {
  // linear_map takes M as an Eigen::Ref: a block of a larger matrix has an outer stride larger
  // than its rows, so the contiguous kernel must not be used on it.
  Eigen::MatrixXd big = Eigen::MatrixXd::Ones(4, 3);
  const switchyard::Zonotope z(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 2));
  big(3, 0) = std::numeric_limits<double>::quiet_NaN();  // outside the top-left 2 x 2 block
  CHECK_NOTHROW((void)switchyard::linear_map(big.topLeftCorner(2, 2), z));
  big(1, 1) = std::numeric_limits<double>::infinity();  // inside it
  CHECK_THROWS_AS((void)switchyard::linear_map(big.topLeftCorner(2, 2), z), std::invalid_argument);
}
