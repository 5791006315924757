// Embeds switchyard's set library in another program: a zonotope pushed through a contracting
// linear map until it provably lies inside a box. Exits non-zero if anything is off.
#include <cstdio>

#include <Eigen/Dense>
#include <switchyard/sets.hpp>

int main() {
  using namespace switchyard;
  Eigen::MatrixXd G(2, 3);
  G << 1.0, 0.5, 0.0,
       0.0, 0.5, 1.0;
  Zonotope z(Eigen::Vector2d(0.0, 0.0), G);
  const Box target(Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(0.5, 0.5), Boundary::Open);

  Eigen::Matrix2d A;
  A << 0.8, 0.1,
       -0.1, 0.8;
  int steps = 0;
  while (!contains(target, z).holds() && steps < 100) {
    z = reduce_order(linear_map(A, z), 2);
    ++steps;
  }
  const auto result = contains(target, z);
  std::printf("after %d steps: %s (%s test)\n", steps, result.holds() ? "contained" : "not contained",
              result.exact ? "exact" : "sufficient");
  return result.holds() && steps > 0 ? 0 : 1;
}
