#pragma once
// Verified linear algebra for the containment tests (private header).

#include <Eigen/Core>

#include <optional>

namespace switchyard::detail {

/// An upper bound of ||B^{-1}||_inf for a square B, proven with outward rounding: with X an
/// approximate inverse and theta >= ||I - X B||_inf, theta < 1 gives
/// ||B^{-1}||_inf <= ||X||_inf / (1 - theta). nullopt when B is (numerically) singular.
std::optional<double> inverse_norm_bound(const Eigen::MatrixXd& B);

/// An enclosure [lo, hi] of the exact solution of M x = b (M square), or nullopt.
struct VectorEnclosure {
  Eigen::VectorXd lo, hi;
};
std::optional<VectorEnclosure> verified_solve(const Eigen::MatrixXd& M, const Eigen::VectorXd& b);

/// Indices of n columns of G (n = G.rows()) that form a basis of R^n, chosen by QR with column
/// pivoting, and certified by inverse_norm_bound. nullopt if none is found (G rank-deficient or
/// too ill-conditioned); then the zonotope is treated as possibly flat.
struct Basis {
  std::vector<Eigen::Index> cols;
  double inverse_norm;  // >= ||B^{-1}||_inf
};
std::optional<Basis> certified_basis(const Eigen::MatrixXd& G);

}  // namespace switchyard::detail
