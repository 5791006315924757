#pragma once
// The consistency test S_i(r_i) ⊆ Pre_i(S_j(r_j), r_i) (Definition 3, eq. 3.3) and the set
// R^ij of consistent reference pairs (eq. 3.5), as the graph module consumes them.

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/explanation.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::reach {

enum class Consistency {
  Consistent,     ///< proven: every state of S_i(r_i) enters S_j(r_j) by t*, staying in X_i
  NotConsistent,  ///< proven: a structural reason or a witness trajectory
  Unknown,        ///< the over-approximation could not decide
};

/// The one spelling of a verdict, the same in JSON, CSV, DOT, messages and docs (docs/graph.md):
/// "consistent", "not-consistent", "unknown".
const char* to_string(Consistency c);

/// The consistency verdict for one reference pair (r_i, r_j).
struct ConsistencyResult {
  Consistency verdict = Consistency::Unknown;
  /// When Consistent: every trajectory from S_i(r_i) has entered S_j(r_j) by t* = entry_upper
  /// without leaving X_i before (it is inside at t* itself unless inside_at_t_star is false),
  /// and no trajectory can have entered before entry_lower.
  double entry_lower = 0.0;
  double entry_upper = 0.0;
  /// False when the states of S_i(r_i) already inside S_j(r_j) were set aside (they entered at
  /// t = 0 and may leave S_j again): then only those that start outside S_j are known to be
  /// inside at t*; every state has still entered by t* (the paper's Pre_i, first entry).
  bool inside_at_t_star = true;
  std::string reason;                     ///< why, in words, for every verdict
  std::optional<Eigen::VectorXd> witness;  ///< NotConsistent: an initial state that fails
  /// Which inequality decided (or, for Unknown, limited) the verdict, and by how much
  /// (filled with the reason; docs/graph.md, "Explanations").
  Explanation explanation;
};

struct ConsistencyOptions {
  /// Only the tube up to this time is used; Unknown if undecided by then.
  double horizon = std::numeric_limits<double>::infinity();
};

/// Decide (3.3) for one pair. Preconditions: tube was computed by mode_tube(from, ...),
/// r_from ∈ from.references, r_to ∈ to.references, both modes over the same state space.
ConsistencyResult consistent_switch(const SetpointMode& from, const SetpointMode& to,
                                    const Eigen::VectorXd& r_from, const Eigen::VectorXd& r_to,
                                    const ModeTube& tube, const ConsistencyOptions& options = {});

/// Whether R^ij is a product R_i^ij × R_j^ij (Algorithm 1 needs one).
enum class ProductShape {
  Product,     ///< R^ij ⊇ from_refs × to_refs, and (up to the approximation) equal to it
  NotProduct,  ///< proven: (a,b), (c,d) ∈ R^ij with (a,d) provably inconsistent
  Unknown,     ///< neither could be shown
  Empty,       ///< no consistent pair was found (see verdict for proven vs. unknown)
};

/// The one spelling of a shape (docs/graph.md): "product", "not-product", "unknown", "empty".
const char* to_string(ProductShape s);

/// R^ij over R_i × R_j for one ordered pair of modes.
struct PairAnalysis {
  Consistency verdict = Consistency::Unknown;  ///< Consistent: some pair proven consistent
  ProductShape shape = ProductShape::Unknown;
  /// When shape == Product: every (r_i, r_j) ∈ from_refs × to_refs is proven consistent.
  std::optional<Box> from_refs;
  std::optional<Box> to_refs;
  /// When shape != Product and the option was asked for: a product box inside R^ij (sound:
  /// never contains an inconsistent pair), as large as the method finds.
  std::optional<std::pair<Box, Box>> largest_product;
  /// Over the product box (or the largest product): [earliest entry of any state, latest t*].
  double entry_lower = 0.0;
  double entry_upper = 0.0;
  bool inside_at_t_star = true;  ///< as in ConsistencyResult
  std::string reason;  ///< for rejected pairs: the proof or why undecided; for products: how
  std::optional<Eigen::VectorXd> witness;  ///< a failing initial state where one is known
  /// The inequality that decided (or limited) the verdict, at the references it was decided
  /// at (a product box, a grid pair, a NotProduct pair); docs/graph.md, "Explanations".
  Explanation explanation;
};

struct PairOptions {
  bool largest_product_when_not_product = false;  ///< beyond the paper: offer a product inside
  double horizon = std::numeric_limits<double>::infinity();
  /// Grid of reference pairs (points per reference axis) used to find consistent pairs, the
  /// candidate product box and NotProduct witnesses; every verdict is then proven exactly on
  /// boxes (box-in-polytope) or points, never read off the grid.
  int grid_points = 9;
  /// At most this many grid pairs: grid_points is lowered until grid_points^(m_i+m_j) fits.
  std::size_t grid_budget = 4096;
  /// Keep the per-sample table of the pair in the tube's cache (later consistent_switch calls
  /// on the same pair reuse it). A graph build analyses each pair once and turns this off:
  /// the tables of N² pairs would not fit in memory.
  bool keep_table = true;
  /// Unbounded reference coordinates (hover: R²) are explored on [-cap, cap] (a product box may
  /// still come out unbounded when the inequalities do not involve that coordinate).
  double unbounded_cap = 100.0;
};

/// R^ij for the ordered pair (from, to). Uses the affine-in-reference structure: the tube of
/// `from` is computed once (mode_tube) and reused for every target and every reference.
PairAnalysis analyse_pair(const SetpointMode& from, const SetpointMode& to, const ModeTube& from_tube,
                          const PairOptions& options = {});

/// Whether every pair of the product box from_box × to_box is proven consistent (exact test of
/// the box against each time's polytope of the inner approximation of R^ij). On success,
/// entry bounds over the box: [earliest possible entry, latest t*]. Unbounded boxes allowed.
struct BoxCheck {
  bool consistent = false;
  double entry_lower = 0.0;
  double entry_upper = 0.0;
};
BoxCheck check_product_box(const SetpointMode& from, const SetpointMode& to, const ModeTube& from_tube,
                           const Box& from_box, const Box& to_box, double horizon = std::numeric_limits<double>::infinity());

}  // namespace switchyard::reach
