#pragma once
// One pair's verdict and the inequality that decided it, as `switchyard explain` reports it
// (in words and as JSON) and Python's switchyard.explain returns it: at one reference pair
// (reach::consistent_switch) or over R_i x R_j (reach::analyse_pair).

#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include <Eigen/Core>

#include <switchyard/graph/build.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/pair_analysis.hpp>

namespace switchyard::graph {

struct ExplainedPair {
  std::uint32_t from = 0, to = 0;
  /// Both given (one reference pair, the result a ConsistencyResult) or neither (R^ij, a
  /// PairAnalysis).
  std::optional<Eigen::VectorXd> from_ref, to_ref;
  std::variant<reach::ConsistencyResult, reach::PairAnalysis> result;
  const reach::Explanation& explanation() const;
};

/// The pair (from, to) of `lib` with `tube` = mode_tube(lib.modes[from], options.tube).
/// Preconditions (std::invalid_argument otherwise): from_ref and to_ref both given or both
/// absent, of the modes' reference dimensions; consistent_switch's own checks (references
/// inside R_i and R_j, finite) apply to a given pair.
ExplainedPair explain_pair(const ModeLibrary& lib, std::uint32_t from, std::uint32_t to, const std::optional<Eigen::VectorXd>& from_ref,
                           const std::optional<Eigen::VectorXd>& to_ref, const reach::ModeTube& tube, const BuildOptions& options);

/// The verdict, the R^ij box or entry time, the reason and the explanation in words, one
/// "  field: value" line each after a headline, numbers at %.6g (docs/graph.md, "explain").
std::string explained_pair_text(const ModeLibrary& lib, const ExplainedPair& e);

/// The JSON object of `switchyard explain --json` (dump(2), with a final newline):
/// {"from", "to", ["from_ref", "to_ref"], "verdict", ["shape", "from_refs", "to_refs"],
/// "entry_time", "reason", "witness", "explanation"}.
std::string explained_pair_json(const ModeLibrary& lib, const ExplainedPair& e);

/// A vector as "[a, b]" and a box as "[a, b] x (c, d)" at %.6g, for messages.
std::string format_vector_g6(const Eigen::VectorXd& v);
std::string format_box_g6(const Box& b);

}  // namespace switchyard::graph
