#include <switchyard/supervisor/guard_table.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace switchyard::supervisor {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("guard table: " + what); }

std::string at(const char* kind, std::size_t i) { return std::string(kind) + "[" + std::to_string(i) + "]"; }

void check_box(const GuardTable& t, std::uint32_t box, std::uint32_t dim, const std::string& where) {
  if (box >= t.boxes.size()) fail(where + ": box index " + std::to_string(box) + " out of range");
  if (t.boxes[box].dim != dim)
    fail(where + ": expected a box of dimension " + std::to_string(dim) + ", got " + std::to_string(t.boxes[box].dim));
}

void check_region(const GuardTable& t, std::uint32_t region, bool allow_refs, const std::string& where) {
  if (region == kNone) return;
  if (region >= t.regions.size()) fail(where + ": region index out of range");
  const GuardRegion& g = t.regions[region];
  if (g.row_begin > g.row_end || g.row_end > t.rows.size()) fail(where + ": region rows out of range");
  if (!allow_refs)
    for (std::uint32_t k = g.row_begin; k < g.row_end; ++k)
      if (t.rows[k].ref_count != 0) fail(where + ": a constraint row must not depend on the reference");
}

}  // namespace

void validate(const GuardTable& t) {
  if (t.state_dim == 0) fail("state_dim: expected at least 1");
  for (double v : t.coefficients)
    if (!std::isfinite(v)) fail("coefficients: expected finite numbers");
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const GuardRow& r = t.rows[k];
    if (static_cast<std::uint64_t>(r.coef) + t.state_dim + r.ref_count > t.coefficients.size())
      fail(at("rows", k) + ": coefficients out of range");
    if (std::isnan(r.bound) || !(r.ref_error >= 0) || !std::isfinite(r.ref_error) || r.strict > 1)
      fail(at("rows", k) + ": expected a bound (not NaN), a finite ref_error >= 0 and strict 0 or 1");
  }
  for (std::size_t k = 0; k < t.regions.size(); ++k) {
    const GuardRegion& g = t.regions[k];
    if (g.row_begin > g.row_end || g.row_end > t.rows.size()) fail(at("regions", k) + ": rows out of range");
    if (g.exact > 1 || g.available > 1) fail(at("regions", k) + ": exact and available must be 0 or 1");
  }
  if (t.box_lower.size() != t.box_upper.size()) fail("box bounds: lower and upper differ in length");
  for (std::size_t k = 0; k < t.boxes.size(); ++k) {
    const GuardBox& b = t.boxes[k];
    if (static_cast<std::uint64_t>(b.begin) + b.dim > t.box_lower.size()) fail(at("boxes", k) + ": bounds out of range");
    for (std::uint32_t i = 0; i < b.dim; ++i)
      if (std::isnan(t.box_lower[b.begin + i]) || std::isnan(t.box_upper[b.begin + i]))
        fail(at("boxes", k) + ": NaN bound");
    if (b.open > 1) fail(at("boxes", k) + ": open must be 0 or 1");
  }
  for (double v : t.ref_values)
    if (!std::isfinite(v)) fail("ref_values: expected finite numbers");
  if (t.modes.empty()) fail("modes: expected at least one");
  for (std::size_t i = 0; i < t.modes.size(); ++i) {
    const GuardMode& m = t.modes[i];
    const std::string where = at("modes", i) + " '" + m.name + "'";
    if (m.name.empty()) fail(where + ": expected a name");
    for (char c : m.name)
      if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
        fail(where + ": name must be made of [A-Za-z0-9_]");
    check_box(t, m.references, m.ref_dim, where + " references");
    check_region(t, m.initial, true, where + " initial");
    check_region(t, m.constraints, false, where + " constraints");
    if (m.initial != kNone) {
      const GuardRegion& g = t.regions[m.initial];
      for (std::uint32_t k = g.row_begin; k < g.row_end; ++k)
        if (t.rows[k].ref_count > m.ref_dim) fail(where + " initial: a row has more reference coefficients than ref_dim");
    }
  }
  for (std::size_t k = 0; k < t.transitions.size(); ++k) {
    const GuardTransition& tr = t.transitions[k];
    const std::string where = at("transitions", k);
    if (tr.from >= t.modes.size() || tr.to >= t.modes.size()) fail(where + ": mode index out of range");
    check_box(t, tr.from_refs, t.modes[tr.from].ref_dim, where + " from_refs");
    check_box(t, tr.to_refs, t.modes[tr.to].ref_dim, where + " to_refs");
    if (static_cast<std::uint64_t>(tr.default_to_ref) + t.modes[tr.to].ref_dim > t.ref_values.size())
      fail(where + ": default_to_ref out of range");
    if (std::isnan(tr.entry_lower) || std::isnan(tr.entry_upper)) fail(where + ": NaN entry time");
  }
  if (!t.plan_steps.empty() && t.plan_switches.size() + 1 != t.plan_steps.size())
    fail("plan_switches: expected one fewer than plan_steps");
  if (t.plan_steps.empty() && !t.plan_switches.empty()) fail("plan_switches: given without plan_steps");
  for (std::size_t k = 0; k < t.plan_steps.size(); ++k) {
    const GuardPlanStep& s = t.plan_steps[k];
    const std::string where = at("plan_steps", k);
    if (s.mode >= t.modes.size()) fail(where + ": mode index out of range");
    const std::uint32_t d = t.modes[s.mode].ref_dim;
    if (static_cast<std::uint64_t>(s.reference) + d > t.ref_values.size()) fail(where + ": reference out of range");
    check_box(t, s.allowed, d, where + " allowed");
    const GuardBox& b = t.boxes[s.allowed];
    for (std::uint32_t i = 0; i < d; ++i) {
      const double v = t.ref_values[s.reference + i], lo = t.box_lower[b.begin + i], hi = t.box_upper[b.begin + i];
      if (!(b.open ? (lo < v && v < hi) : (lo <= v && v <= hi)))
        fail(where + ": the reference is outside the set the plan allows for it");
    }
  }
  for (std::size_t k = 0; k < t.plan_switches.size(); ++k)
    if (std::isnan(t.plan_switches[k].entry_lower) || std::isnan(t.plan_switches[k].entry_upper))
      fail(at("plan_switches", k) + ": NaN entry time");
}

}  // namespace switchyard::supervisor
