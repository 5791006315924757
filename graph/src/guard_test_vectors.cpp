#include <switchyard/graph/guard_export.hpp>

#include <cmath>
#include <stdexcept>
#include <variant>

#include <fmt/format.h>

#include <switchyard/graph/execute.hpp>
#include <switchyard/supervisor/guard_file.hpp>

namespace switchyard::graph {
namespace {

namespace sv = switchyard::supervisor;

bool has_polytope_block(const reach::SetpointMode& m) {
  for (const auto& e : m.initial_base.blocks())
    if (std::holds_alternative<HPolytope>(e.set)) return true;
  return false;
}

/// A reference of the box: its chosen point, or (one time in four) a coordinate moved onto a
/// finite bound and 0-2 nextafter steps beside it.
Eigen::VectorXd sample_reference(const sv::GuardTable& t, std::uint32_t box, const Eigen::VectorXd& chosen,
                                 std::mt19937_64& rng) {
  Eigen::VectorXd r = chosen;
  const sv::GuardBox& b = t.boxes[box];
  if (b.dim == 0 || std::uniform_int_distribution<int>(0, 3)(rng) != 0) return r;
  const std::uint32_t k = std::uniform_int_distribution<std::uint32_t>(0, b.dim - 1)(rng);
  const bool upper = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
  const double v = upper ? t.box_upper[b.begin + k] : t.box_lower[b.begin + k];
  if (!std::isfinite(v)) return r;
  double x = v;
  const int steps = std::uniform_int_distribution<int>(-2, 2)(rng);
  for (int s = 0; s < std::abs(steps); ++s) x = std::nextafter(x, steps > 0 ? HUGE_VAL : -HUGE_VAL);
  r(static_cast<Eigen::Index>(k)) = x;
  return r;
}

Eigen::VectorXd span_vector(std::span<const double> s) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(s.size()));
  for (std::size_t k = 0; k < s.size(); ++k) v(static_cast<Eigen::Index>(k)) = s[k];
  return v;
}

void append(std::string& out, const Eigen::VectorXd& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    out += ' ';
    out += sv::hex_double(v(k));
  }
}

}  // namespace

Eigen::VectorXd sample_near_region(const reach::SetpointMode& mode, const Eigen::VectorXd& r, const sv::GuardTable& t,
                                   std::uint32_t region, double spread, std::mt19937_64& rng) {
  Eigen::VectorXd centre, x;
  if (has_polytope_block(mode)) {
    centre = mode.equilibrium(r);
    std::normal_distribution<double> normal(0.0, 1.0);
    x = centre;
    for (Eigen::Index k = 0; k < x.size(); ++k) x(k) += normal(rng);
  } else {
    centre = sample_initial_state(mode, r, nullptr);
    x = sample_initial_state(mode, r, &rng);
  }
  x = centre + std::uniform_real_distribution<double>(0.0, spread)(rng) * (x - centre);
  if (region == sv::kNone || std::uniform_int_distribution<int>(0, 1)(rng) == 0) return x;
  const sv::GuardRegion& g = t.regions[region];
  if (g.row_begin == g.row_end) return x;
  const sv::GuardRow& row = t.rows[std::uniform_int_distribution<std::uint32_t>(g.row_begin, g.row_end - 1)(rng)];
  const double* a = t.coefficients.data() + row.coef;
  std::vector<std::uint32_t> nonzero;
  for (std::uint32_t i = 0; i < t.state_dim; ++i)
    if (a[i] != 0.0) nonzero.push_back(i);
  if (nonzero.empty()) return x;
  const std::uint32_t i = nonzero[std::uniform_int_distribution<std::size_t>(0, nonzero.size() - 1)(rng)];
  double rest = 0.0;
  for (std::uint32_t l = 0; l < t.state_dim; ++l)
    if (l != i) rest += a[l] * x(l);
  for (std::uint32_t j = 0; j < row.ref_count; ++j) rest += a[t.state_dim + j] * r(j);
  double xi = (row.bound - rest) / a[i];
  if (std::uniform_int_distribution<int>(0, 1)(rng) == 0) {
    const int steps = std::uniform_int_distribution<int>(-4, 4)(rng);
    for (int s = 0; s < std::abs(steps); ++s) xi = std::nextafter(xi, steps > 0 ? HUGE_VAL : -HUGE_VAL);
  } else {
    // Just beyond the rounding: a relative offset ±10^-k, k in [9, 15], with the row's scale.
    const double scale = std::max(std::fabs(xi), std::fabs(row.bound / a[i])) + 1e-300;
    const double k = std::uniform_real_distribution<double>(9.0, 15.0)(rng);
    xi += (std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0 : -1.0) * scale * std::pow(10.0, -k);
  }
  x(i) = xi;
  return x;
}

std::string guard_test_vectors(const std::vector<reach::SetpointMode>& modes, const sv::Supervisor& sup, std::size_t count,
                               std::uint64_t seed) {
  const sv::GuardTable& t = sup.table();
  if (modes.size() != t.modes.size()) throw std::invalid_argument("guard_test_vectors: the modes do not match the table");
  std::mt19937_64 rng(seed);
  std::string out = fmt::format("switchyard-guard-vectors 1 {}\n", count);
  const int kinds = 2 + (t.transitions.empty() ? 0 : 1) + (t.plan_steps.size() < 2 ? 0 : 1);
  for (std::size_t q = 0; q < count; ++q) {
    int kind = std::uniform_int_distribution<int>(0, kinds - 1)(rng);
    if (kind == 2 && t.transitions.empty()) kind = 3;
    if (kind <= 1) {
      const auto i = std::uniform_int_distribution<std::uint32_t>(0, static_cast<std::uint32_t>(modes.size() - 1))(rng);
      const sv::GuardMode& gm = t.modes[i];
      const Eigen::VectorXd r = sample_reference(t, gm.references, choose_reference(modes[i].references), rng);
      if (kind == 0) {
        const Eigen::VectorXd x = sample_near_region(modes[i], r, t, gm.initial, 1.6, rng);
        const auto m = sup.initial_membership(i, {r.data(), static_cast<std::size_t>(r.size())}, {x.data(), static_cast<std::size_t>(x.size())});
        out += fmt::format("I {}", i);
        append(out, r);
        append(out, x);
      out += fmt::format(" {}\n", static_cast<int>(m));
      } else {
        const Eigen::VectorXd x = sample_near_region(modes[i], r, t, gm.constraints, 2.5, rng);
        const auto m = sup.constraint_membership(i, {x.data(), static_cast<std::size_t>(x.size())});
        out += fmt::format("C {}", i);
        append(out, x);
        out += fmt::format(" {}\n", static_cast<int>(m));
      }
    } else if (kind == 2) {
      const auto k = std::uniform_int_distribution<std::uint32_t>(0, static_cast<std::uint32_t>(t.transitions.size() - 1))(rng);
      const sv::GuardTransition& tr = t.transitions[k];
      const sv::GuardBox& fb = t.boxes[tr.from_refs];
      Box from_box(Eigen::Map<const Eigen::VectorXd>(t.box_lower.data() + fb.begin, fb.dim),
                   Eigen::Map<const Eigen::VectorXd>(t.box_upper.data() + fb.begin, fb.dim),
                   fb.open ? Boundary::Open : Boundary::Closed);
      const Eigen::VectorXd rf = sample_reference(t, tr.from_refs, choose_reference(from_box), rng);
      const Eigen::VectorXd rt = sample_reference(
          t, tr.to_refs, span_vector({t.ref_values.data() + tr.default_to_ref, t.modes[tr.to].ref_dim}), rng);
      const Eigen::VectorXd x = sample_near_region(modes[tr.to], rt, t, t.modes[tr.to].initial, 1.6, rng);
      const auto v = sup.check_transition(k, {rf.data(), static_cast<std::size_t>(rf.size())},
                                          {rt.data(), static_cast<std::size_t>(rt.size())}, {x.data(), static_cast<std::size_t>(x.size())});
      out += fmt::format("T {}", k);
      append(out, rf);
      append(out, rt);
      append(out, x);
      out += fmt::format(" {}\n", static_cast<int>(v));
    } else {
      const auto k = std::uniform_int_distribution<std::uint32_t>(0, static_cast<std::uint32_t>(t.plan_steps.size() - 2))(rng);
      const std::uint32_t next = t.plan_steps[k + 1].mode;
      const Eigen::VectorXd rn = span_vector(sup.plan_reference(k + 1));
      const Eigen::VectorXd x = sample_near_region(modes[next], rn, t, t.modes[next].initial, 1.6, rng);
      const auto rule = static_cast<sv::SwitchRule>(std::uniform_int_distribution<int>(0, 1)(rng));
      const double tstar = t.plan_switches[k].entry_upper;
      double time = std::uniform_real_distribution<double>(0.0, 2.0 * tstar + 1.0)(rng);
      if (std::uniform_int_distribution<int>(0, 3)(rng) == 0) {
        time = tstar;
        const int steps = std::uniform_int_distribution<int>(-1, 1)(rng);
        if (steps != 0) time = std::nextafter(time, steps > 0 ? HUGE_VAL : -HUGE_VAL);
      }
      const auto v = sup.check_plan_switch(k, rule, time, {x.data(), static_cast<std::size_t>(x.size())});
      out += fmt::format("P {} {} {}", k, static_cast<int>(rule), sv::hex_double(time));
      append(out, x);
      out += fmt::format(" {}\n", static_cast<int>(v));
    }
  }
  return out;
}

}  // namespace switchyard::graph
