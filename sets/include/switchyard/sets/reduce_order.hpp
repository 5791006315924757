#pragma once
// Order reduction: a zonotope with fewer generators that contains the given one.

#include <switchyard/sets/zonotope.hpp>

namespace switchyard {

enum class ReductionMethod {
  /// Girard (HSCC 2005): keep the n(order-1) generators with the largest ||g||_1 - ||g||_inf,
  /// enclose the others in their interval hull (n axis-aligned generators).
  Girard,
  /// Combastel (2003): keep the generators with the largest ||g||_2, box the others.
  Combastel,
  /// PCA (Kopetzki et al. 2017): the kept generators are chosen as in Girard, the removed ones
  /// are boxed in the frame of the principal axes of the removed generators, which is never
  /// worse than the axis-aligned box in volume for elongated remainders.
  Pca,
};

/// Returns Z' ⊇ Z with at most floor(order * n) generators (Z itself when it has no more).
/// Soundness: the box of the removed generators is computed with upward rounding, so Z' ⊇ Z
/// holds in exact arithmetic for Girard and Combastel; for Pca the rotation is in double.
/// Preconditions (std::invalid_argument otherwise): order >= 1 (NaN rejected; +inf keeps Z),
/// method one of the three enumerators.
Zonotope reduce_order(const Zonotope& z, double order, ReductionMethod method = ReductionMethod::Girard);
/// The same, reusing the storage of a temporary `z` (Girard and Combastel compact the kept
/// generators in place); the result is identical.
Zonotope reduce_order(Zonotope&& z, double order, ReductionMethod method = ReductionMethod::Girard);

}  // namespace switchyard
