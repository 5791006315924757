#pragma once
// The on-line supervisor (docs/supervisor.md): per control step, given the active mode, its
// reference and the measured state, which switches the consistent control mode graph proves
// safe now, and whether the state is within what the active mode was proven for.
//
// Soundness: "Inside" and a permitted switch are true in exact arithmetic for the sets the
// table was written from. Each row a·x + c·r ≤ b is evaluated in double with a forward error
// bound e (Higham's γ_N with a factor 2 for the bound's own rounding, plus the reference
// coefficients' error and an underflow term): a row holds only when fl(a·x + c·r − b) ≤ −e,
// is violated only when it is > e, and is undecided in between. Guards of balls and
// zonotopes are inner approximations (the writer's), so outside them a state is undecided,
// never "outside".
//
// After construction no query allocates, and each query's time is bounded by the rows it
// reads (the target's guard, the active mode's constraints).

#include <cstddef>
#include <cstdint>
#include <span>

#include <switchyard/supervisor/guard_table.hpp>

namespace switchyard::supervisor {

enum class Membership : std::uint8_t {
  Inside,     ///< proven inside (exact arithmetic)
  Outside,    ///< proven outside (only for sets the table describes exactly)
  Undecided,  ///< within rounding of the boundary, outside an inner approximation, or invalid input
};

/// Why a switch is not permitted now; None means permitted. Every reason but None keeps the
/// active mode: the supervisor never permits a switch the graph does not prove.
enum class Refusal : std::uint8_t {
  None = 0,
  InvalidInput = 1,            ///< index out of range, wrong dimension, NaN or infinite number
  SourceReferenceOutside = 2,  ///< r_i ∉ R_i^ij (or not the plan's reference)
  TargetReferenceOutside = 3,  ///< r_j ∉ R_j^ij
  GuardMissing = 4,            ///< no guard was written for S_j (a set without an inner approximation)
  NotInGuard = 5,              ///< x ∈ S_j(r_j) is not proven
  TooEarly = 6,                ///< rule AfterEntryTime: the time in the mode is below t*
  LastStep = 7,                ///< the plan has no switch after this step
};

/// The two switching rules of reach::simulate and the paper's run.
enum class SwitchRule : std::uint8_t {
  FirstEntry = 0,      ///< switch as soon as x ∈ S_{k+1}(r_{k+1}) is proven
  AfterEntryTime = 1,  ///< and the time in the mode is at least the guaranteed entry time t*
};

const char* to_string(Membership m);
const char* to_string(Refusal r);

class Supervisor {
 public:
  /// Validates the table (std::invalid_argument otherwise) and indexes the transitions by
  /// source mode. The only allocations of the supervisor's life happen here.
  explicit Supervisor(GuardTable table);

  const GuardTable& table() const { return table_; }
  std::uint32_t state_dim() const { return table_.state_dim; }
  std::size_t mode_count() const { return table_.modes.size(); }
  std::size_t transition_count() const { return table_.transitions.size(); }
  std::size_t plan_length() const { return table_.plan_steps.size(); }

  /// x ∈ S_i(r): Inside when proven; Outside only for an exactly described set.
  Membership initial_membership(std::uint32_t mode, std::span<const double> r, std::span<const double> x) const;
  /// x ∈ X_i (Inside also for a mode without constraints).
  Membership constraint_membership(std::uint32_t mode, std::span<const double> x) const;
  /// r ∈ R_i (exact comparisons). False for a wrong dimension or NaN.
  bool reference_allowed(std::uint32_t mode, std::span<const double> r) const;

  /// Transition t (of the graph) from its mode with reference r_from into its target with
  /// reference r_to, at state x: None when r_from ∈ R_i^ij, r_to ∈ R_j^ij and x ∈ S_j(r_to)
  /// is proven.
  Refusal check_transition(std::uint32_t transition, std::span<const double> r_from, std::span<const double> r_to,
                           std::span<const double> x) const;
  /// The transitions out of `mode` that check_transition permits with each transition's
  /// default target reference; their indices are written to out (at most out.size(), in
  /// ascending order). Returns how many are permitted (may exceed out.size()).
  std::size_t permitted_transitions(std::uint32_t mode, std::span<const double> r_from, std::span<const double> x,
                                    std::span<std::uint32_t> out) const;
  /// The outgoing transitions of a mode: indices [first, last) into table().transitions.
  std::pair<std::uint32_t, std::uint32_t> transitions_from(std::uint32_t mode) const;

  /// Plan step k -> k+1 at state x after `time_in_step` seconds in step k: None when x ∈
  /// S_{k+1}(r_{k+1}) is proven and, for AfterEntryTime, time_in_step ≥ t* of the switch.
  Refusal check_plan_switch(std::size_t step, SwitchRule rule, double time_in_step, std::span<const double> x) const;
  /// The reference of plan step k (modes[plan_steps[k].mode].ref_dim values).
  std::span<const double> plan_reference(std::size_t step) const;

 private:
  Membership region_membership(std::uint32_t region, std::span<const double> r, std::span<const double> x) const;
  bool box_contains(std::uint32_t box, std::span<const double> r) const;
  bool finite_state(std::span<const double> x) const;

  GuardTable table_;
  std::vector<std::uint32_t> out_offsets_;  ///< transitions are sorted by source; mode i: [out_offsets_[i], out_offsets_[i+1])
};

/// What the plan executor decided at one control step.
struct PlanStepReport {
  bool switched = false;       ///< the executor moved to the next step at this call
  std::uint32_t step = 0;      ///< the active step after the call
  Refusal refusal = Refusal::None;  ///< why it did not switch (LastStep in the last step)
  Membership constraints = Membership::Inside;  ///< x ∈ X of the step active before the call
  /// Off-plan: the time in the step exceeds t* and the next guard does not hold. The guarantee
  /// says this cannot happen from a state in S_k(r_k) under the model; the executor keeps the
  /// mode (it never switches without the guard) and reports it.
  bool overdue = false;
};

/// Runs a plan step by step: the state of the plan (active step, time it was entered) over a
/// Supervisor that must outlive it. No allocation.
class PlanExecutor {
 public:
  PlanExecutor(const Supervisor& supervisor, SwitchRule rule);
  /// Starts the plan at step 0 at time t0; returns x0 ∈ S_0(r_0) (the guarantee needs Inside).
  Membership reset(double t0, std::span<const double> x0);
  /// One control step at time t (non-decreasing) and state x.
  PlanStepReport step(double t, std::span<const double> x);

  std::uint32_t active_step() const { return step_; }
  std::uint32_t active_mode() const;
  std::span<const double> active_reference() const { return supervisor_->plan_reference(step_); }
  double step_entered_at() const { return entered_; }

 private:
  const Supervisor* supervisor_;
  SwitchRule rule_;
  std::uint32_t step_ = 0;
  double entered_ = 0;
};

}  // namespace switchyard::supervisor
