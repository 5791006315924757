#pragma once
// Sign-exact 2x2 determinants (private header).

#include <Eigen/Core>

#include <cmath>

namespace switchyard::detail {

/// a.x * b.y - a.y * b.x by Kahan's algorithm with fused multiply-adds. Its relative error is at
/// most 2u (Jeannerod, Louvet, Muller 2013), so the sign is exact and an exact zero gives 0,
/// barring underflow of the products. Must be called in round-to-nearest.
inline double cross2(double ax, double ay, double bx, double by) {
  const double w = ay * bx;
  const double e = std::fma(-ay, bx, w);  // w - ay*bx, exact
  const double f = std::fma(ax, by, -w);  // ax*by - w, rounded once
  return f + e;
}

inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return cross2(a.x(), a.y(), b.x(), b.y()); }

}  // namespace switchyard::detail
