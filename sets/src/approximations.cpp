// Ball approximations, Pontryagin differences and convex-hull enclosures.

#include <switchyard/sets/ball_approximation.hpp>
#include <switchyard/sets/convex_hull.hpp>
#include <switchyard/sets/interval.hpp>
#include <switchyard/sets/limits.hpp>
#include <switchyard/sets/pontryagin_difference.hpp>

#include "check.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace switchyard {

namespace {
// Regular polygon generators of length len at angles pi j / k.
Eigen::MatrixXd polygon_generators(int k, double len) {
  Eigen::MatrixXd g(2, k);
  for (int j = 0; j < k; ++j) {
    const double a = std::numbers::pi * j / k;
    g(0, j) = len * std::cos(a);
    g(1, j) = len * std::sin(a);
  }
  return g;
}
constexpr double kSlack = 1e-15;
}  // namespace

BallApproximation outer_zonotope(const Ball& b, int k) {
  const Eigen::Index n = b.dim();
  const double r = b.radius();
  if (n == 2) {
    if (k < 2 || k > limits::kMaxPolygonGenerators)
      detail::fail(fmt::format("outer_zonotope(Ball): expected k in [2, {}] generators, got {}", limits::kMaxPolygonGenerators, k));
    const double h = std::numbers::pi / (2.0 * k);
    // The circumscribed 2k-gon has inradius r: edge half-length (generator length) r tan(h).
    const double len = r * std::tan(h) * (1 + 8 * kSlack);
    return {Zonotope(b.center(), polygon_generators(k, len)), r * (1 / std::cos(h) - 1) * (1 + 8 * kSlack) + 4 * kSlack * r};
  }
  const double len = r * (1 + 4 * kSlack);
  return {Zonotope(b.center(), len * Eigen::MatrixXd::Identity(n, n)), r * (std::sqrt(static_cast<double>(n)) - 1) + 4 * kSlack * r};
}

BallApproximation inner_zonotope(const Ball& b, int k) {
  const Eigen::Index n = b.dim();
  const double r = b.radius();
  if (n == 2) {
    if (k < 2 || k > limits::kMaxPolygonGenerators)
      detail::fail(fmt::format("inner_zonotope(Ball): expected k in [2, {}] generators, got {}", limits::kMaxPolygonGenerators, k));
    const double h = std::numbers::pi / (2.0 * k);
    // The inscribed 2k-gon has circumradius r: generator length r sin(h).
    const double len = r * std::sin(h) * (1 - 8 * kSlack);
    return {Zonotope(b.center(), polygon_generators(k, len)), r * (1 - std::cos(h)) + 16 * kSlack * r};
  }
  const double len = r / std::sqrt(static_cast<double>(n)) * (1 - 8 * kSlack);
  return {Zonotope(b.center(), len * Eigen::MatrixXd::Identity(n, n)), r * (1 - 1 / std::sqrt(static_cast<double>(n))) + 16 * kSlack * r};
}

HPolytope pontryagin_difference(const HPolytope& p, const Zonotope& z) {
  detail::require_same_dim(p.dim(), z.dim(), "pontryagin_difference(HPolytope, Zonotope)");
  const Eigen::Index n = z.dim();
  Eigen::VectorXd b(p.num_constraints());
  {
    // b_k - h_Z(a_k), with h_Z(a_k) rounded up, and the subtraction rounded down as -(h - b).
    RoundUpward up;
    for (Eigen::Index k = 0; k < p.num_constraints(); ++k) {
      const Eigen::VectorXd a = p.A().row(k).transpose();
      double h = 0;
      {
        double u = 0, v = 0;
        for (Eigen::Index i = 0; i < n; ++i) u += a(i) * z.center()(i), v += (-a(i)) * z.center()(i);
        h = u;
        (void)v;
      }
      for (Eigen::Index j = 0; j < z.num_generators(); ++j) {
        double u = 0, v = 0;
        for (Eigen::Index i = 0; i < n; ++i) u += a(i) * z.generators()(i, j), v += (-a(i)) * z.generators()(i, j);
        h += std::max(u, v);
      }
      b(k) = p.b()(k) == std::numeric_limits<double>::infinity() ? p.b()(k) : -(h - p.b()(k));  // +inf stays +inf
    }
    memory_barrier();
  }
  for (Eigen::Index k = 0; k < b.size(); ++k)
    if (!(b(k) > -std::numeric_limits<double>::infinity()))
      detail::fail(fmt::format("pontryagin_difference(HPolytope, Zonotope): the offset of row {} overflows to -inf", k));
  return HPolytope(p.A(), std::move(b), p.boundary());
}

std::optional<Box> pontryagin_difference(const Box& bx, const Zonotope& z) {
  detail::require_same_dim(bx.dim(), z.dim(), "pontryagin_difference(Box, Zonotope)");
  const Eigen::Index n = z.dim();
  Eigen::VectorXd lo(n), hi(n);
  {
    RoundUpward up;
    Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
    for (Eigen::Index j = 0; j < z.num_generators(); ++j) s += z.generators().col(j).cwiseAbs();
    // lo = l - c + s rounded up (inward); hi = u - c - s rounded down: -((c + s) - u).
    lo = (bx.lower() - z.center()) + s;
    hi = -((z.center() + s) - bx.upper());
    memory_barrier();
  }
  // Free coordinates stay free (also when s overflows, where inf - inf would give NaN).
  for (Eigen::Index i = 0; i < n; ++i) {
    if (bx.lower()(i) == -std::numeric_limits<double>::infinity()) lo(i) = bx.lower()(i);
    if (bx.upper()(i) == std::numeric_limits<double>::infinity()) hi(i) = bx.upper()(i);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(lo(i) <= hi(i))) return std::nullopt;
    if (bx.boundary() == Boundary::Open && lo(i) == hi(i)) return std::nullopt;
  }
  return Box(std::move(lo), std::move(hi), bx.boundary());
}

Zonotope convex_hull_enclosure(const Zonotope& a, const Zonotope& b) {
  detail::require_same_dim(a.dim(), b.dim(), "convex_hull_enclosure");
  const Zonotope& big = a.num_generators() >= b.num_generators() ? a : b;
  const Zonotope& small = a.num_generators() >= b.num_generators() ? b : a;
  const Eigen::Index n = a.dim(), k = small.num_generators(), extra = big.num_generators() - k;
  Eigen::MatrixXd g(n, 2 * k + 1 + extra);
  // Halves first (x/2 ± y/2 cannot overflow where (x ± y)/2 can).
  g.leftCols(k) = 0.5 * big.generators().leftCols(k) + 0.5 * small.generators();
  g.col(k) = 0.5 * big.center() - 0.5 * small.center();
  g.middleCols(k + 1, k) = 0.5 * big.generators().leftCols(k) - 0.5 * small.generators();
  g.rightCols(extra) = big.generators().rightCols(extra);
  return Zonotope(0.5 * a.center() + 0.5 * b.center(), std::move(g));
}

}  // namespace switchyard
