#pragma once
// Mode sequences on the consistent control mode graph: minimum number of switches (BFS) or
// minimum guaranteed time (Dijkstra on the t* upper bounds), with references chosen inside the
// sets the path requires (Proposition 1, Theorem 1).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/graph/consistent_graph.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::graph {


enum class Cost {
  Switches,  ///< fewest mode switches (breadth-first search)
  Time,      ///< least sum of entry-time upper bounds t* (Dijkstra): a guaranteed time to reach the target
};

struct PlanRequest {
  std::uint32_t from = 0;  ///< start mode q_S
  std::uint32_t to = 0;    ///< target mode q_F
  std::optional<Eigen::VectorXd> from_ref;  ///< r_S, when the user fixes it
  std::optional<Eigen::VectorXd> to_ref;    ///< r_F, when the user fixes it
  Cost cost = Cost::Switches;
};

/// One visit of a mode along the plan.
struct PlanStep {
  std::uint32_t mode = 0;
  Eigen::VectorXd reference;  ///< r_i, constant while in this mode
  Box allowed;                ///< the set the path requires of r_i (R_i^ij ∩ R_i^ik, or one of them at the ends)
};

/// The switch out of steps[k] into steps[k+1].
struct PlanSwitch {
  std::uint32_t from = 0;
  std::uint32_t to = 0;
  std::uint32_t transition = 0;  ///< index into ConsistentGraph::transitions
  double entry_lower = 0;        ///< the switch cannot happen before this time in mode `from`
  double entry_upper = 0;        ///< and it is guaranteed possible by this time
  std::string condition;         ///< "x ∈ S_to(r_to)" with the numbers
};

struct Plan {
  std::vector<PlanStep> steps;            ///< the mode sequence q_S ... q_F
  std::vector<std::size_t> submodes;      ///< q_S^S. q_.^S. ... q_F^.F: two per switch
  std::vector<PlanSwitch> switches;       ///< steps.size() - 1 of them
  double time_bound = 0;                  ///< sum of entry_upper: q_F is entered by then
};

enum class PlanStatus {
  Found,
  NoPath,        ///< no sequence exists for any reference: `blocking` says which pairs block it
  BadReference,  ///< a user-given reference is outside what every sequence requires
};

struct Blocker {
  std::uint32_t from = 0;
  std::uint32_t to = 0;
  std::string reason;
};

struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  std::optional<Plan> plan;
  std::string message;            ///< for NoPath and BadReference: why, in words
  std::vector<Blocker> blocking;  ///< NoPath: the rejected pairs (or missing links) at the border of what is reachable
};

/// Searches a built graph; construction builds a Boost.Graph compressed-sparse-row copy of
/// (Q_c, ->_c) once, queries are const and may run concurrently.
class Planner {
 public:
  /// `mode_references` are the R_i of the modes (to validate user references), one per mode.
  Planner(const ConsistentGraph& graph, std::vector<Box> mode_references);
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// Throws std::invalid_argument for mode indices out of range or references of the wrong
  /// dimension or with NaN.
  PlanResult plan(const PlanRequest& request) const;

  const ConsistentGraph& graph() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A finite point of `box`: the midpoint of each bounded coordinate; for an unbounded one the
/// preferred value (0 when none) clamped into it, moved 1 inside an open bound it falls on.
Eigen::VectorXd choose_reference(const Box& box, const std::optional<Eigen::VectorXd>& preferred = std::nullopt);

/// Whether x ∈ box (strict inequalities when the box is Open).
bool box_contains(const Box& box, const Eigen::VectorXd& x);

/// "[a, b] x (c, d)" and "[1, 2]" for messages.
std::string format_box(const Box& box);
std::string format_vector(const Eigen::VectorXd& v);

}  // namespace switchyard::graph
