#pragma once
// The documented size limits of the sets API and the error that reports them.
//
// Every function whose work grows faster than its input (vertex and facet enumeration, the
// containment LP) checks its worst-case work against these limits before starting, so that no
// call runs for minutes or exhausts memory. Options outside their documented range are
// rejected with std::invalid_argument; inputs whose work would exceed a limit with
// SizeLimitError (also a std::invalid_argument, so callers that report bad input catch both).

#include <stdexcept>

namespace switchyard {

/// The input is valid but the work or memory it needs exceeds a documented limit below.
class SizeLimitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace limits {

/// Largest ContainmentOptions::max_facets and halfspaces(Zonotope, max_facets) accepted.
inline constexpr long kMaxFacets = 1'000'000;
/// Largest ContainmentOptions::max_vertex_log2 and sign_vertices(z, max_log2) accepted: at most
/// 2^20 (about 10^6) sign vertices are enumerated.
inline constexpr int kMaxVertexLog2 = 20;
/// Facet enumeration (exact Zonotope ⊆ Zonotope, halfspaces) is used only while its estimated
/// work, (number of facet pairs) x (n^3 + n (m_outer + m_inner)), is at most this (measured
/// about 0.1 µs per unit on the 2-core machine: about a second); above it containment takes
/// the LP and halfspaces throws SizeLimitError.
inline constexpr double kMaxFacetWork = 1e7;
/// Sign-vertex enumeration (exact Zonotope ⊆ Ball) is used only while 2^m x n x m (2 m^2 in
/// 2-D) is at most this (measured about 0.05 µs per unit: about a second); otherwise the
/// sufficient test.
inline constexpr double kMaxVertexWork = 2e7;
/// The Sadraddini-Tedrake LP of Zonotope ⊆ Zonotope has about (2 n + 2) m_outer (m_inner + 1)
/// non-zero coefficients; above this contains() throws SizeLimitError before building it.
/// Measured (Clp dual simplex, random sets): 2·10^4 in 0.6 s, 3.6·10^4 in 1.4 s, 7·10^4 in
/// 4.6 s, 3.2·10^5 in 69 s; a point (m_inner = 0) 9·10^3 in 0.6 s, 4.5·10^4 in 9.4 s.
inline constexpr double kMaxLpNonzeros = 2e4;
/// Largest k of outer_zonotope / inner_zonotope of a 2-D ball (generators of the polygon).
inline constexpr int kMaxPolygonGenerators = 1 << 20;

}  // namespace limits

}  // namespace switchyard
