#pragma once
// Algorithm 1 of the paper: the consistent control mode graph (Q_c, ->_c) with submodes,
// built from the N x N matrix of pairwise results R^ij (reach::PairAnalysis).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/reach/invariance.hpp>
#include <switchyard/reach/pair_analysis.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::graph {

/// Where a transition comes from.
enum class Origin {
  Paper,         ///< R^ij is a product R_i^ij x R_j^ij (Algorithm 1 as written)
  ProductCover,  ///< beyond the paper: a product box inside a non-product R^ij (option product_cover)
};

/// The one spelling of an origin (docs/graph.md, "Verdict spellings"): "paper", "product-cover".
const char* to_string(Origin o);

/// A transition q_i^ij -> q_j^ij of ->_c. Every (r_i, r_j) in from_refs x to_refs is consistent.
struct Transition {
  std::uint32_t from = 0;  ///< mode index i
  std::uint32_t to = 0;    ///< mode index j
  Box from_refs;           ///< R_i^ij
  Box to_refs;             ///< R_j^ij
  double entry_lower = 0;  ///< no state of S_i(r_i) can have entered S_j(r_j) before this time
  double entry_upper = 0;  ///< every state of S_i(r_i) has entered S_j(r_j) by this time (t*)
  Origin origin = Origin::Paper;
  std::string how;         ///< reach's explanation
  reach::Explanation explanation;  ///< the inequality that limits it (reach::PairAnalysis::explanation)
};

/// Why the ordered pair (i, j) is not a transition.
enum class RejectionKind {
  NotConsistent,  ///< proven: no consistent pair (a structural reason or a witness)
  NotProduct,     ///< R^ij is non-empty but proven not to be a product set
  Unknown,        ///< the analysis could not decide consistency or the product shape
};

/// The one spelling of a rejection kind, the same in JSON, DOT, messages and docs
/// (docs/graph.md, "Verdict spellings"): "not-consistent", "not-product", "unknown".
const char* to_string(RejectionKind k);

struct Rejection {
  std::uint32_t from = 0;
  std::uint32_t to = 0;
  RejectionKind kind = RejectionKind::Unknown;
  std::string reason;
  std::optional<Eigen::VectorXd> witness;  ///< a failing initial state, when reach found one
  reach::Explanation explanation;          ///< the inequality that decided it (reach::PairAnalysis::explanation)
};

/// Options of consistent_graph.
struct GraphOptions {
  /// Beyond the paper: a pair whose R^ij is not a product but for which reach supplied
  /// `largest_product` becomes a transition with origin ProductCover.
  bool product_cover = false;
};

/// The consistent control mode graph (Q_c, ->_c).
///
/// Submodes: transition t has two submodes, its exit submode q_i^ij (id 2t, in mode i) and its
/// entry submode q_j^ij (id 2t+1, in mode j). Edges of ->_c: exit(t) -> entry(t) for every
/// transition, and entry(a) -> exit(b) ("links") whenever a.to == b.from and
/// a.to_refs ∩ b.from_refs ≠ ∅ (R_j^ij ∩ R_j^jk ≠ ∅: one reference r_j serves both).
struct ConsistentGraph {
  std::vector<std::string> modes;  ///< names, index = mode index
  /// Assumption 1 per mode (graph/assumption1.hpp), when the graph was built from a library
  /// (build_graph, build_graph_stored, MPI): the pairs were restricted to the proven
  /// references before Algorithm 1. Empty for a graph made from pairs alone.
  std::vector<reach::InvarianceResult> assumption1;
  std::vector<Transition> transitions;  ///< ordered by (from, to)
  std::vector<Rejection> rejected;      ///< every ordered pair that is not a transition, by (from, to)

  /// Links in compressed rows: the exits linked from entry(a) are
  /// link_targets[link_offsets[a] .. link_offsets[a+1]) (transition indices, ascending).
  std::vector<std::uint64_t> link_offsets;
  std::vector<std::uint32_t> link_targets;

  /// Transitions leaving mode i: out_transitions[out_offsets[i] .. out_offsets[i+1]); entering j:
  /// in_transitions[in_offsets[j] .. in_offsets[j+1]).
  std::vector<std::uint32_t> out_offsets, out_transitions;
  std::vector<std::uint32_t> in_offsets, in_transitions;

  std::size_t mode_count() const { return modes.size(); }
  std::size_t submode_count() const { return 2 * transitions.size(); }
  std::size_t link_count() const { return link_targets.size(); }
  /// Fraction of the N² ordered pairs that are transitions.
  double edge_density() const;

  /// "q2^q1-q2" for the submode of mode q2 entered from q1 (the paper's q_2^12); a cover piece
  /// (origin ProductCover) gets the suffix "*"; the entry copy of a self-transition q^q-q gets a
  /// prime after that ("q^q-q'", Fig. 6's q_i^{ii}′), so that every submode has its own name.
  std::string submode_name(std::size_t submode) const;
  std::uint32_t submode_mode(std::size_t submode) const;
  /// The rejection of (i, j), or nullptr when (i, j) is a transition.
  const Rejection* rejection(std::uint32_t from, std::uint32_t to) const;
  /// The transition (i, j), or nullptr.
  const Transition* transition(std::uint32_t from, std::uint32_t to) const;
};

/// Whether two boxes of the same dimension intersect (closed: touching counts; when either box
/// is open the intersection must have non-empty interior in every coordinate).
bool intersects(const Box& a, const Box& b);
/// The intersection of two intersecting boxes (Open when either is).
Box intersection(const Box& a, const Box& b);

/// Algorithm 1. `pairs` is the N x N matrix in row-major order: pairs[i * N + j] is R^ij for the
/// switch from mode i to mode j. The mode interconnections keep a pair when reach proved it
/// consistent over a product (shape Product with from_refs and to_refs); every other pair is
/// kept in `rejected` with its reason. The N³ submode interconnections run over flat arrays of
/// bounds, in parallel over modes. Throws std::invalid_argument when the sizes disagree or a
/// Product result lacks its boxes.
ConsistentGraph consistent_graph(const std::vector<std::string>& mode_names,
                                 const std::vector<reach::PairAnalysis>& pairs, const GraphOptions& options = {});
/// The same graph from pair results the caller gives up: their reasons, boxes and explanations
/// are moved into the transitions and rejections instead of copied, and `pairs` is left empty
/// (a large build then holds each result once).
ConsistentGraph consistent_graph(const std::vector<std::string>& mode_names, std::vector<reach::PairAnalysis>&& pairs,
                                 const GraphOptions& options = {});

}  // namespace switchyard::graph
