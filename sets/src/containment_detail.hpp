#pragma once
// Internal containment results that carry the generator coefficients of a witness, so that a
// block of a product can lift its witness back to the full-dimensional zonotope.

#include <switchyard/sets/containment.hpp>

namespace switchyard::detail {

struct ZonotopeTest {
  ContainmentResult result;
  /// For NotContained: coefficients xi (||xi||_inf <= 1) with c + G xi outside the outer set.
  Eigen::VectorXd xi;
};

ZonotopeTest box_contains(const Box& outer, const Zonotope& inner);
ZonotopeTest hpolytope_contains(const HPolytope& outer, const Zonotope& inner);
ZonotopeTest ball_contains(const Ball& outer, const Zonotope& inner, const ContainmentOptions& options);
ZonotopeTest zonotope_contains(const Zonotope& outer, const Zonotope& inner, const ContainmentOptions& options);

/// Throws std::invalid_argument unless every field of `o` is in its documented range.
void check_options(const ContainmentOptions& o, const char* what);

/// Throws SizeLimitError when the Sadraddini-Tedrake LP for outer (m_outer non-zero
/// generators) ⊇ inner would exceed limits::kMaxLpNonzeros.
void check_lp_size(Eigen::Index n, Eigen::Index m_outer, Eigen::Index m_inner, const char* what);

/// Fills result.witness = c + G xi for a NotContained test.
inline ContainmentResult with_witness(ZonotopeTest t, const Zonotope& inner) {
  if (t.result.verdict == Verdict::NotContained && !t.result.witness)
    t.result.witness = inner.center() + inner.generators() * t.xi;
  return std::move(t.result);
}

/// Sign pattern xi_j = sign(d . g_j) (ties +1) of the support point in direction d.
Eigen::VectorXd sign_pattern(const Zonotope& z, const Eigen::Ref<const Eigen::VectorXd>& d);

}  // namespace switchyard::detail
