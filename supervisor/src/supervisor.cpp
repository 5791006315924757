#include <switchyard/supervisor/supervisor.hpp>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "row_sign.hpp"

namespace switchyard::supervisor {

const char* to_string(Membership m) {
  switch (m) {
    case Membership::Inside: return "inside";
    case Membership::Outside: return "outside";
    case Membership::Undecided: return "undecided";
  }
  return "?";
}

const char* to_string(Refusal r) {
  switch (r) {
    case Refusal::None: return "permitted";
    case Refusal::InvalidInput: return "invalid input";
    case Refusal::SourceReferenceOutside: return "source reference outside R_i^ij";
    case Refusal::TargetReferenceOutside: return "target reference outside R_j^ij";
    case Refusal::GuardMissing: return "no guard for the target's initial set";
    case Refusal::NotInGuard: return "state not proven inside the target's initial set";
    case Refusal::TooEarly: return "before the guaranteed entry time";
    case Refusal::LastStep: return "last step of the plan";
  }
  return "?";
}

Supervisor::Supervisor(GuardTable table) : table_(std::move(table)) {
  validate(table_);
  const auto n_modes = static_cast<std::uint32_t>(table_.modes.size());
  out_offsets_.assign(n_modes + 1, 0);
  for (std::size_t t = 0; t < table_.transitions.size(); ++t) {
    const auto& tr = table_.transitions[t];
    if (t > 0 && tr.from < table_.transitions[t - 1].from)
      throw std::invalid_argument("guard table: transitions must be sorted by source mode");
    ++out_offsets_[tr.from + 1];
  }
  for (std::uint32_t i = 0; i < n_modes; ++i) out_offsets_[i + 1] += out_offsets_[i];
}

bool Supervisor::finite_state(std::span<const double> x) const {
  if (x.size() != table_.state_dim) return false;
  for (double v : x)
    if (!std::isfinite(v)) return false;
  return true;
}

bool Supervisor::box_contains(std::uint32_t box, std::span<const double> r) const {
  const GuardBox& b = table_.boxes[box];
  if (r.size() != b.dim) return false;
  for (std::uint32_t k = 0; k < b.dim; ++k) {
    const double lo = table_.box_lower[b.begin + k], hi = table_.box_upper[b.begin + k];
    const bool in = b.open ? (lo < r[k] && r[k] < hi) : (lo <= r[k] && r[k] <= hi);
    if (!in) return false;  // also for NaN
  }
  return true;
}

Membership Supervisor::region_membership(std::uint32_t region, std::span<const double> r,
                                         std::span<const double> x) const {
  const GuardRegion& g = table_.regions[region];
  if (!g.available) return Membership::Undecided;
  bool all_hold = true;
  for (std::uint32_t k = g.row_begin; k < g.row_end; ++k) {
    const GuardRow& row = table_.rows[k];
    const int sign = detail::row_sign(table_, row, x.data(), r.data());
    if (sign > 0) return g.exact ? Membership::Outside : Membership::Undecided;
    if (sign == 0) all_hold = false;
  }
  return all_hold ? Membership::Inside : Membership::Undecided;
}

Membership Supervisor::initial_membership(std::uint32_t mode, std::span<const double> r, std::span<const double> x) const {
  if (mode >= table_.modes.size() || !finite_state(x)) return Membership::Undecided;
  const GuardMode& m = table_.modes[mode];
  if (r.size() != m.ref_dim) return Membership::Undecided;
  for (double v : r)
    if (!std::isfinite(v)) return Membership::Undecided;
  if (m.initial == kNone) return Membership::Undecided;
  return region_membership(m.initial, r, x);
}

Membership Supervisor::constraint_membership(std::uint32_t mode, std::span<const double> x) const {
  if (mode >= table_.modes.size() || !finite_state(x)) return Membership::Undecided;
  const GuardMode& m = table_.modes[mode];
  if (m.constraints == kNone) return Membership::Inside;
  return region_membership(m.constraints, {}, x);
}

bool Supervisor::reference_allowed(std::uint32_t mode, std::span<const double> r) const {
  return mode < table_.modes.size() && box_contains(table_.modes[mode].references, r);
}

Refusal Supervisor::check_transition(std::uint32_t transition, std::span<const double> r_from,
                                     std::span<const double> r_to, std::span<const double> x) const {
  if (transition >= table_.transitions.size() || !finite_state(x)) return Refusal::InvalidInput;
  const GuardTransition& tr = table_.transitions[transition];
  for (double v : r_from)
    if (!std::isfinite(v)) return Refusal::InvalidInput;
  for (double v : r_to)
    if (!std::isfinite(v)) return Refusal::InvalidInput;
  if (!box_contains(tr.from_refs, r_from)) return Refusal::SourceReferenceOutside;
  if (!box_contains(tr.to_refs, r_to)) return Refusal::TargetReferenceOutside;
  const GuardMode& target = table_.modes[tr.to];
  if (target.initial == kNone || !table_.regions[target.initial].available) return Refusal::GuardMissing;
  return region_membership(target.initial, r_to, x) == Membership::Inside ? Refusal::None : Refusal::NotInGuard;
}

std::pair<std::uint32_t, std::uint32_t> Supervisor::transitions_from(std::uint32_t mode) const {
  if (mode >= table_.modes.size()) return {0, 0};
  return {out_offsets_[mode], out_offsets_[mode + 1]};
}

std::size_t Supervisor::permitted_transitions(std::uint32_t mode, std::span<const double> r_from,
                                              std::span<const double> x, std::span<std::uint32_t> out) const {
  const auto [first, last] = transitions_from(mode);
  std::size_t count = 0;
  for (std::uint32_t t = first; t < last; ++t) {
    const GuardTransition& tr = table_.transitions[t];
    const std::span<const double> r_to(table_.ref_values.data() + tr.default_to_ref, table_.modes[tr.to].ref_dim);
    if (check_transition(t, r_from, r_to, x) != Refusal::None) continue;
    if (count < out.size()) out[count] = t;
    ++count;
  }
  return count;
}

std::span<const double> Supervisor::plan_reference(std::size_t step) const {
  if (step >= table_.plan_steps.size()) return {};
  const GuardPlanStep& s = table_.plan_steps[step];
  return {table_.ref_values.data() + s.reference, table_.modes[s.mode].ref_dim};
}

Refusal Supervisor::check_plan_switch(std::size_t step, SwitchRule rule, double time_in_step,
                                      std::span<const double> x) const {
  if (step >= table_.plan_steps.size() || !finite_state(x) || std::isnan(time_in_step)) return Refusal::InvalidInput;
  if (step + 1 == table_.plan_steps.size()) return Refusal::LastStep;
  const GuardMode& target = table_.modes[table_.plan_steps[step + 1].mode];
  if (target.initial == kNone || !table_.regions[target.initial].available) return Refusal::GuardMissing;
  if (rule == SwitchRule::AfterEntryTime && !(time_in_step >= table_.plan_switches[step].entry_upper))
    return Refusal::TooEarly;
  return region_membership(target.initial, plan_reference(step + 1), x) == Membership::Inside ? Refusal::None
                                                                                             : Refusal::NotInGuard;
}

PlanExecutor::PlanExecutor(const Supervisor& supervisor, SwitchRule rule) : supervisor_(&supervisor), rule_(rule) {
  if (supervisor.plan_length() == 0) throw std::invalid_argument("PlanExecutor: the guard table has no plan");
}

std::uint32_t PlanExecutor::active_mode() const { return supervisor_->table().plan_steps[step_].mode; }

Membership PlanExecutor::reset(double t0, std::span<const double> x0) {
  step_ = 0;
  entered_ = t0;
  return supervisor_->initial_membership(active_mode(), active_reference(), x0);
}

PlanStepReport PlanExecutor::step(double t, std::span<const double> x) {
  PlanStepReport rep;
  rep.step = step_;
  rep.constraints = supervisor_->constraint_membership(active_mode(), x);
  const double in_step = t - entered_;
  rep.refusal = supervisor_->check_plan_switch(step_, rule_, in_step, x);
  if (rep.refusal == Refusal::None) {
    ++step_;
    entered_ = t;
    rep.switched = true;
    rep.step = step_;
    return rep;
  }
  if (rep.refusal != Refusal::LastStep && rep.refusal != Refusal::InvalidInput)
    rep.overdue = in_step > supervisor_->table().plan_switches[step_].entry_upper;
  return rep;
}

}  // namespace switchyard::supervisor
