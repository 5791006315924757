#pragma once
// Facet normals of a zonotope (private header).

#include <switchyard/sets/zonotope.hpp>

#include <optional>
#include <vector>

namespace switchyard::detail {

/// One pair of opposite facets {x : ±a . x = h(±a)} spanned by n-1 generators.
struct FacetNormal {
  Eigen::VectorXd a;   // approximate normal, in double
  Eigen::VectorXd lo;  // [lo, hi] encloses an exact normal a* of the facet (same scale as a)
  Eigen::VectorXd hi;
  bool certified = false;  // lo/hi are a proven enclosure
};

struct FacetNormals {
  std::vector<FacetNormal> normals;
  /// Subsets of generators whose normal could not be enclosed (rank-deficient in floating point
  /// but not provably so). While > 0, the normals may miss a facet.
  long uncertain = 0;
};

/// Number of facets 2 C(m, n-1) of a zonotope with m generators in general position (an upper
/// bound otherwise); saturates at LONG_MAX.
long facet_count_bound(Eigen::Index m, Eigen::Index n);

/// Estimated flops of facet enumeration and the support comparisons: `count` facets (2 per
/// normal), each a verified n x n solve plus O(n) per generator of `m_total` (both sets).
double facet_work(long count, Eigen::Index n, Eigen::Index m_total);

/// The normals of all (n-1)-subsets of the non-zero generators. Exactly parallel subsets
/// (provably rank-deficient, as in 2-D/3-D with sign-exact determinants) are skipped.
/// Precondition: facet_count_bound(...) is acceptable to the caller.
FacetNormals facet_normals(const Zonotope& z);

/// Columns of z that are not exactly zero.
std::vector<Eigen::Index> nonzero_generators(const Zonotope& z);

}  // namespace switchyard::detail
