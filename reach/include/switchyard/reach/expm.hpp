#pragma once
// Sound enclosures of the matrix exponential e^{At} and of the input integral
// Γ(t) = ∫_0^t e^{As} ds: interval Taylor series with a remainder bound, scaling and squaring,
// all in outward-rounded arithmetic (Boost.Interval, "opposite" trick under RoundUpward).

#include <Eigen/Dense>

namespace switchyard::reach {

/// An interval matrix in midpoint-radius form: every entry of the enclosed matrix M satisfies
/// |M_ij − mid_ij| <= rad_ij in exact arithmetic.
struct MatrixEnclosure {
  Eigen::MatrixXd mid;
  Eigen::MatrixXd rad;
  /// Whether the exact matrix m lies inside (checked with a relative slack of `slack`).
  bool encloses(const Eigen::MatrixXd& m, double slack = 0.0) const;
};

/// e^{At} for t >= 0. Preconditions (std::invalid_argument otherwise): A square, finite, t
/// finite and >= 0. Taylor order 18 after scaling ||A t||_inf / 2^s <= 1/2, remainder
/// ||X||^{19}/19! / (1 − ||X||/20) added to every entry, then s interval squarings.
MatrixEnclosure expm_enclosure(const Eigen::MatrixXd& A, double t);

/// Both e^{At} and Γ(t) = ∫_0^t e^{As} ds (= A^{-1}(e^{At} − I) when A is invertible), from
/// the exponential of the augmented matrix [[A, I], [0, 0]] t.
struct ExpAndIntegral {
  MatrixEnclosure phi;
  MatrixEnclosure gamma;
};
ExpAndIntegral expm_and_integral(const Eigen::MatrixXd& A, double t);

/// Upper bounds, entry by entry, of e^{|A| t} − I (first) and e^{|A| t} − I − |A| t (second),
/// where |A| is the entrywise absolute value (nonnegative matrices, upward rounding).
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> abs_exp_remainders(const Eigen::MatrixXd& A, double t);

}  // namespace switchyard::reach
