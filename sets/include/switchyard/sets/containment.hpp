#pragma once
// Containment tests with a tri-state verdict.
//
// Semantics of a ContainmentResult r = contains(outer, inner):
// - Contained: inner ⊆ outer holds in exact arithmetic for the given double data (the last
//   inequality of every test is evaluated with outward rounding);
// - NotContained: inner ⊄ outer is proven the same way; `witness` is then a point of inner that
//   is outside outer (computed in double from an exact description such as a sign pattern of
//   the generators, so it may be off by rounding);
// - Unknown: the test could not decide (a sufficient test failed, or the decision lies within
//   rounding error of the boundary).
// `exact` says whether the test used decides containment (Unknown then only near rounding
// ties) or is only sufficient for Contained. `method` names the test (short, no allocation).

#include <switchyard/sets/ball.hpp>
#include <switchyard/sets/box.hpp>
#include <switchyard/sets/hpolytope.hpp>
#include <switchyard/sets/limits.hpp>
#include <switchyard/sets/product_set.hpp>
#include <switchyard/sets/zonotope.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>

namespace switchyard {

enum class Verdict { Contained, NotContained, Unknown };

struct ContainmentResult {
  Verdict verdict = Verdict::Unknown;
  bool exact = false;
  std::optional<Eigen::VectorXd> witness;
  std::string method;
  /// Proven contained.
  bool holds() const { return verdict == Verdict::Contained; }
};

/// Tuning of the tests whose cost grows with the size of the sets. Every function taking
/// options checks the ranges below first (std::invalid_argument otherwise).
struct ContainmentOptions {
  /// Zonotope ⊆ Zonotope / Box ⊆ Zonotope: use the outer zonotope's facets while it has at
  /// most this many (and their work is within limits::kMaxFacetWork), otherwise the
  /// Sadraddini-Tedrake linear program. Range [0, limits::kMaxFacets]; 0 = always the LP.
  long max_facets = 4096;
  /// Zonotope ⊆ Ball above 2-D: enumerate the 2^m sign vertices while m <= this (and
  /// 2^m n m <= limits::kMaxVertexWork). Range [0, limits::kMaxVertexLog2].
  int max_vertex_log2 = 12;
};

// Size limits (limits.hpp): Zonotope ⊆ Zonotope, Box ⊆ Zonotope and point ∈ Zonotope throw
// SizeLimitError when they would need the LP and it would have more than
// limits::kMaxLpNonzeros non-zero coefficients (about 2 n m_outer (m_inner + 1)). Every other
// containment test runs in time polynomial in the input with the exponential parts bounded
// by the limits above.

// --- points: inner is a single point x (size must equal outer.dim()) --------------------------
ContainmentResult contains(const Box& outer, const Eigen::Ref<const Eigen::VectorXd>& x);
ContainmentResult contains(const Ball& outer, const Eigen::Ref<const Eigen::VectorXd>& x);
ContainmentResult contains(const HPolytope& outer, const Eigen::Ref<const Eigen::VectorXd>& x);
/// Exact: facets while few, otherwise the LP, which is exact for a point (membership).
ContainmentResult contains(const Zonotope& outer, const Eigen::Ref<const Eigen::VectorXd>& x,
                           const ContainmentOptions& options = {});
ContainmentResult contains(const ProductSet& outer, const Eigen::Ref<const Eigen::VectorXd>& x);

// --- zonotopes in other sets ------------------------------------------------------------------
/// Exact: c_i ± sum_j |g_ij| against the bounds, in two rounding-mode switches, no allocation
/// unless a witness is returned.
ContainmentResult contains(const Box& outer, const Zonotope& inner);
/// Exact: a_k . c + sum_j |a_k . g_j| <= b_k for every row.
ContainmentResult contains(const HPolytope& outer, const Zonotope& inner);
/// Exact in 2-D (the polygon's vertices, while 2 m^2 <= limits::kMaxVertexWork) and above 2-D
/// while the inner zonotope has at most 2^max_vertex_log2 sign vertices (and 2^m n m <=
/// limits::kMaxVertexWork); otherwise sufficient (triangle inequality and interval hull).
ContainmentResult contains(const Ball& outer, const Zonotope& inner, const ContainmentOptions& options = {});
/// Block by block on the projections of inner; the witness is a full-dimensional point of inner.
ContainmentResult contains(const ProductSet& outer, const Zonotope& inner,
                           const ContainmentOptions& options = {});

/// Exact through the outer zonotope's facets (method "facets") while it has at most
/// options.max_facets; otherwise the Sadraddini-Tedrake LP solved by Clp and verified with
/// outward rounding (method "lp", sufficient only: exact = false). NotContained in the LP case
/// comes from a separating direction (the LP dual, the axes, sampled facet normals).
ContainmentResult contains(const Zonotope& outer, const Zonotope& inner, const ContainmentOptions& options = {});

// --- boxes in other sets ----------------------------------------------------------------------
/// Exact comparisons of bounds.
ContainmentResult contains(const Box& outer, const Box& inner);
/// As Zonotope ⊆ Zonotope on the box's zonotope; an unbounded box is never contained, an Open
/// box with a zero-width coordinate (empty) always is.
ContainmentResult contains(const Zonotope& outer, const Box& inner, const ContainmentOptions& options = {});

}  // namespace switchyard
