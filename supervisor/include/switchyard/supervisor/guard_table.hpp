#pragma once
// The guard table: everything the supervisor needs to decide mode switches on-line, as flat
// arrays of numbers and indices (docs/supervisor.md). switchyard writes it (graph's
// guard_table / guard_file_text); the supervisor reads it once and never allocates again.
//
// Conventions. The plant state x has `state_dim` coordinates. A reference r of mode i has
// modes[i].ref_dim coordinates. A row is the linear inequality
//     a · x + c · r − bound ≤ 0   (< 0 when strict),
// a = coefficients[coef .. coef + state_dim), c = coefficients[coef + state_dim .. + ref_count)
// (ref_count is 0 for a row that does not move with the reference). ref_error bounds the error
// of every c_j against the exact coefficient: |c_j − c_j,exact| ≤ ref_error (the writer folds
// x*(r) into c with outward rounding; a, bound are exact or rounded inward).
// A region is the intersection of rows [row_begin, row_end). `exact` says whether the region
// is the set itself (boxes, H-polytopes) or only an inner approximation (balls, zonotopes);
// `available` is 0 when no inner approximation was written (a missing guard: it never holds).

#include <cstdint>
#include <string>
#include <vector>

namespace switchyard::supervisor {

/// The version this library reads and writes (the first line of a guard file).
inline constexpr std::uint32_t kGuardFormatVersion = 1;
/// "No such entry" in index fields (e.g. a mode whose initial set has no guard).
inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;

struct GuardRow {
  std::uint32_t coef = 0;       ///< offset into GuardTable::coefficients
  std::uint32_t ref_count = 0;  ///< number of reference coefficients after the state_dim state ones
  double bound = 0;             ///< b
  double ref_error = 0;         ///< bound on the error of each reference coefficient (>= 0)
  std::uint8_t strict = 0;      ///< 1: a·x + c·r < b (an open set's side)
};

struct GuardRegion {
  std::uint32_t row_begin = 0, row_end = 0;
  std::uint8_t exact = 1;      ///< 1: the rows describe the set exactly; 0: an inner approximation
  std::uint8_t available = 1;  ///< 0: no guard could be written for this set (never holds)
};

/// An axis-aligned box of references: bounds[begin .. begin + dim) of box_lower/box_upper.
struct GuardBox {
  std::uint32_t begin = 0, dim = 0;
  std::uint8_t open = 0;  ///< 1: strict bounds
};

struct GuardMode {
  std::string name;                   ///< [A-Za-z0-9_]+
  std::uint32_t ref_dim = 0;
  std::uint32_t references = 0;       ///< box index: R_i
  std::uint32_t initial = kNone;      ///< region index: S_i(r) (an inner approximation or exact)
  std::uint32_t constraints = kNone;  ///< region index: X_i (exact); kNone: unconstrained
};

/// A transition q_i^ij -> q_j^ij of the consistent graph.
struct GuardTransition {
  std::uint32_t from = 0, to = 0;
  std::uint32_t from_refs = 0;  ///< box index: R_i^ij
  std::uint32_t to_refs = 0;    ///< box index: R_j^ij
  double entry_lower = 0;       ///< the switch cannot happen before this time in mode i
  double entry_upper = 0;       ///< t*: every state of S_i(r_i) has entered S_j(r_j) by then
  std::uint32_t default_to_ref = 0;  ///< offset into ref_values: a reference of R_j^ij (its chosen point)
};

/// One step of a plan: the mode, its constant reference, the set the plan requires of it.
struct GuardPlanStep {
  std::uint32_t mode = 0;
  std::uint32_t reference = 0;  ///< offset into ref_values (modes[mode].ref_dim values)
  std::uint32_t allowed = 0;    ///< box index
};

/// The switch out of plan step k into step k+1.
struct GuardPlanSwitch {
  double entry_lower = 0;
  double entry_upper = 0;  ///< t*: the guaranteed entry time of S_{k+1}(r_{k+1}) from S_k(r_k)
};

struct GuardTable {
  std::uint32_t state_dim = 0;
  std::vector<double> coefficients;
  std::vector<GuardRow> rows;
  std::vector<GuardRegion> regions;
  std::vector<GuardBox> boxes;
  std::vector<double> box_lower, box_upper;
  std::vector<double> ref_values;
  std::vector<GuardMode> modes;
  std::vector<GuardTransition> transitions;  ///< empty for a plan-only table
  std::vector<GuardPlanStep> plan_steps;     ///< empty for a graph-only table
  std::vector<GuardPlanSwitch> plan_switches;  ///< plan_steps.size() - 1 of them (or none)
};

/// Checks every index and size of the table (offsets in range, plan_switches matching
/// plan_steps, finite numbers where they must be, names made of [A-Za-z0-9_]). Throws
/// std::invalid_argument naming the entry and what was expected. The supervisor's queries rely
/// on a validated table and do no bounds checks of their own beyond their arguments.
void validate(const GuardTable& table);

}  // namespace switchyard::supervisor
