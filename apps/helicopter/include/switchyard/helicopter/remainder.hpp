#pragma once
// A sound bound on what the linearisation of a mode neglects.
//
// In error coordinates e = x - x*(r) the closed loop is ė = f(e) = A e + g(e) with
// A = ∂f/∂e(0) (linearisation()) and g(0) = 0, ∂g/∂e(0) = 0. Over a box Ω of errors,
// g(Ω) is enclosed by two forms, both evaluated in outward-rounded interval arithmetic and
// intersected:
//   Lagrange (second order):  g_i(e) = ½ eᵀ H_i(ξ) e + ([J(0)] - A)_i e,  ξ on [0, e],
//                              with H_i over hull(Ω ∪ {0}) by nested forward-mode AD;
//   mean value (first order):  g_i(e) = (J(ξ) - A)_i e,  J over hull(Ω ∪ {0}).
// [J(0)] - A encloses the rounding of A (A is stored in double), so the bound is sound for
// the A that the mode actually uses.

#include <vector>

#include <Eigen/Core>

#include <switchyard/helicopter/controller.hpp>
#include <switchyard/sets/interval.hpp>

namespace switchyard::helicopter {

/// Errors over the tracked coordinates: omega[k] is the range of e[tracked[k]]; the other
/// coordinates are free (they do not enter f) and are taken as 0.
/// Returns the enclosure of g over the tracked rows (same order).
IntervalVector remainder_bound(const Controller& c, const std::vector<Eigen::Index>& tracked,
                               const IntervalVector& omega);

/// The closed-loop Jacobian enclosed over a box of errors (full 8 × 8, other coordinates 0).
IntervalMatrix jacobian_enclosure(const Controller& c, const std::vector<Eigen::Index>& tracked,
                                  const IntervalVector& omega);

}  // namespace switchyard::helicopter
