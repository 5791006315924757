#pragma once
// Zonotope approximations of a Euclidean ball, with a stated bound on the error.

#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/zonotope.hpp>

namespace switchyard {

struct BallApproximation {
  Zonotope zonotope;
  /// Hausdorff distance between the ball and the zonotope is at most this.
  double error_bound;
};

/// Z ⊇ B. In 2-D: the regular 2k-gon circumscribing the circle (k generators of length
/// r tan(pi/2k) at angles pi j/k), error r (1/cos(pi/2k) - 1). Above 2-D: the bounding box
/// (n generators r e_i), error r (sqrt(n) - 1); `k` is ignored. Generator lengths are rounded
/// up and then inflated by a relative 1e-15 so that Z ⊇ B holds despite the rounding of the
/// directions. Preconditions (2-D, std::invalid_argument otherwise): k in [2,
/// limits::kMaxPolygonGenerators]; the generator lengths finite (no overflow of r tan(pi/2k)).
BallApproximation outer_zonotope(const Ball& b, int k = 8);

/// Z ⊆ B. In 2-D: the regular 2k-gon inscribed in the circle (generators r sin(pi/2k)), error
/// r (1 - cos(pi/2k)). Above 2-D: the cube [-r/sqrt(n), r/sqrt(n)]^n, error r (1 - 1/sqrt(n)).
/// Lengths are deflated by a relative 1e-15 against rounding. An Open ball keeps Z ⊆ B strictly
/// only when r > 0.
BallApproximation inner_zonotope(const Ball& b, int k = 8);

}  // namespace switchyard
