#pragma once
// Pole placement for single-input plants by Ackermann's formula:
//     K = e_nᵀ C⁻¹ φ(A),   C = [B, AB, ..., A^{n−1} B],   φ(s) = Π (s − p_i),
// so that A − B K has the characteristic polynomial φ.
//
// Limits (documented in docs/modelling.md, "Gains"): one input only (for several inputs use
// place_poles_multi, pole_placement_multi.hpp, or lqr); C must be invertible
// (the plant controllable) and is ill-conditioned for larger n: the placement is refused when
// cond₁(C) exceeds 1e12, and in any case the gain is checked afterwards (A − B K proven Hurwitz
// when every requested pole has a negative real part).

#include <complex>
#include <vector>

#include <Eigen/Core>

namespace switchyard::model {

/// K (1 × n) with eig(A − B K) = poles. Preconditions (std::invalid_argument otherwise): A n × n,
/// B n × 1, n poles, finite, closed under complex conjugation (non-real poles in conjugate
/// pairs, matched to 1e-12 relative), (A, B) controllable with cond₁(C) ≤ 1e12; when every pole
/// has a negative real part, A − B K is proven Hurwitz (reach::prove_hurwitz) or it throws.
Eigen::MatrixXd place_poles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const std::vector<std::complex<double>>& poles);

}  // namespace switchyard::model
