#pragma once
// Pole placement for plants with several inputs, by the parametric Sylvester-equation method
// (Bhattacharyya and de Souza 1982) with a search for well-conditioned eigenvectors:
//     pick Λ (real, n × n) with the requested spectrum and G (m × n), solve
//     A X − X Λ = B G for X; then with K = G X⁻¹, (A − B K) X = X Λ,
// so that A − B K is similar to Λ and X holds its (generalised) eigenvectors. The freedom in G
// is used for robustness: the eigenvalues of A − B K move the less under perturbations the
// better conditioned X is (Kautsky, Nichols, Van Dooren 1985), so G is the best of `tries`
// random draws, each improved by `refine_steps` steps of a random local search on cond₂ of X
// (columns normalised). A heuristic for the conditioning; the placement itself is exact up to
// rounding and checked afterwards. Λ: real poles on the diagonal, a pair a ± ib as the block
// [[a, b], [−b, a]]; a pole repeated q times forms min(q, m) Jordan chains (a controllable plant
// with m inputs admits at most m independent eigenvectors per eigenvalue).

#include <complex>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace switchyard::model {

struct MultiPlacementOptions {
  int tries = 20;          ///< random draws of G
  int refine_steps = 60;   ///< random local-search steps on the best draw
  std::uint64_t seed = 1;  ///< the search is deterministic for a seed
};

struct MultiPlacement {
  Eigen::MatrixXd K;                 ///< m × n, u = −K x
  double eigenvector_condition = 0;  ///< cond₂ of X with unit columns (1 is the best possible)
  double first_draw_condition = 0;   ///< the same for the first random G (for comparison)
};

/// K with eig(A − B K) = poles. Preconditions (std::invalid_argument otherwise): A n × n, B n × m
/// with m ≥ 1, n poles, finite, closed under conjugation (matched to 1e-12 relative), (A, B)
/// controllable (the rank of [B, AB, …] numerically n). Throws when no draw gives an invertible
/// X, or when the spectrum of A − B K is not within 1e-6 (relative) of the poles for poles that
/// are not repeated; when every pole has a negative real part, A − B K is proven Hurwitz
/// (reach::prove_hurwitz) or it throws. For m = 1 the gain is unique and equals place_poles'.
MultiPlacement place_poles_multi(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                 const std::vector<std::complex<double>>& poles, const MultiPlacementOptions& options = {});

}  // namespace switchyard::model
