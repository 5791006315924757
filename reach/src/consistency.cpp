// consistent_switch: the per-point decision of (3.3). docs/reach.md, "Verdicts".
#include <switchyard/reach/pair_analysis.hpp>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "consistency_detail.hpp"
#include "explain_detail.hpp"
#include "internal.hpp"
#include "pair_table.hpp"
#include "point_scan.hpp"

namespace switchyard::reach {
namespace detail {

void check_pair_inputs(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube, const char* who) {
  if (from.state_dim() != to.state_dim())
    throw std::invalid_argument(fmt::format("{}: modes '{}' and '{}' have different state dimensions ({} and {})", who,
                                            from.name, to.name, from.state_dim(), to.state_dim()));
  if (tube.mode_name != from.name || tube.k != static_cast<Eigen::Index>(from.tracked.size()) ||
      tube.m != from.reference_dim() || !tube.cache)
    throw std::invalid_argument(
        fmt::format("{}: the tube was not computed by mode_tube for mode '{}' (it belongs to '{}')", who, from.name,
                    tube.mode_name));
}

void check_reference(const SetpointMode& mode, const Eigen::VectorXd& r, const char* who) {
  if (r.size() != mode.reference_dim())
    throw std::invalid_argument(fmt::format("{}: reference of mode '{}' must have size {}, got {}", who, mode.name,
                                            mode.reference_dim(), r.size()));
  if (!r.allFinite()) throw std::invalid_argument(fmt::format("{}: reference of mode '{}' has NaN or inf", who, mode.name));
  const auto& R = mode.references;
  for (Eigen::Index l = 0; l < r.size(); ++l)
    if (r(l) < R.lower()(l) || r(l) > R.upper()(l) ||
        (R.boundary() == Boundary::Open && (r(l) == R.lower()(l) || r(l) == R.upper()(l))))
      throw std::invalid_argument(fmt::format("{}: reference {} of mode '{}' is outside R_{} (coordinate {})", who,
                                              fmt::join(r.data(), r.data() + r.size(), ", "), mode.name, mode.name, l));
}

namespace {
// x*(r_i) − shift r_i ∈ base_i for every r_i of the box (the first half of the witness; it
// does not involve the target).
bool equilibrium_in_base(const SetpointMode& from, const Eigen::VectorXd& ri_lo, const Eigen::VectorXd& ri_hi) {
  const Eigen::Index n = from.state_dim();
  const auto tp = tracked_position(from);
  // x*(r_i) − shift r_i ∈ base_i for every r_i of the box: an interval box inside the ProductSet.
  Eigen::VectorXd lo(n), hi(n);
  for (Eigen::Index c = 0; c < n; ++c) {
    if (tp[static_cast<std::size_t>(c)] < 0) {
      lo(c) = hi(c) = 0.0;  // free: unbounded in the base set, any value will do
      continue;
    }
    Interval w(from.equilibrium_offset(c));
    for (Eigen::Index l = 0; l < ri_lo.size(); ++l) {
      const Interval coef = Interval(from.equilibrium_map(c, l)) - Interval(from.initial_shift(c, l));
      if (boost::numeric::lower(coef) == 0.0 && boost::numeric::upper(coef) == 0.0) continue;
      if (!std::isfinite(ri_lo(l)) || !std::isfinite(ri_hi(l))) return false;
      w += coef * Interval(ri_lo(l), ri_hi(l));
    }
    lo(c) = boost::numeric::lower(w);
    hi(c) = boost::numeric::upper(w);
  }
  Eigen::VectorXd mid = 0.5 * (lo + hi);
  Eigen::VectorXd rad(n);
  {
    RoundUpward up;
    rad = (hi - mid).cwiseMax(mid - lo);
  }
  const Zonotope pt(mid, rad.asDiagonal().toDenseMatrix());
  return contains(from.initial_base, pt).holds();
}
}  // namespace

std::optional<std::string> equilibrium_witness_box(const SetpointMode& from, const SetpointMode& to,
                                                   const ModeTube& tube, const PairTable& table,
                                                   const Eigen::VectorXd& ri_lo, const Eigen::VectorXd& ri_hi,
                                                   const Eigen::VectorXd& rj_lo, const Eigen::VectorXd& rj_hi) {
  if (!tube.zero_disturbance_admissible) return std::nullopt;
  // The same r_i box comes back for every target of a graph build: its answer is kept in the
  // tube's cache, by the content of `from` and the box.
  std::pair<std::string, std::vector<double>> key{
      fingerprint(from), [&] {
        std::vector<double> v(ri_lo.data(), ri_lo.data() + ri_lo.size());
        v.insert(v.end(), ri_hi.data(), ri_hi.data() + ri_hi.size());
        return v;
      }()};
  const bool in_base = tube.cache ? tube.cache->find_or_make(tube.cache->equilibrium_in_base, std::move(key),
                                                             [&] { return equilibrium_in_base(from, ri_lo, ri_hi); })
                                  : equilibrium_in_base(from, ri_lo, ri_hi);
  if (!in_base) return std::nullopt;
  // x*_T(r_i) outside the closure of S_j(r_j): some outer row a·x_T + ar·r_j > b, in intervals.
  // Only lower bounds are needed: the interval sums of affine_over_box, written out in one
  // downward-rounding scope (upper ends as −lower(−x)), the same operations in the same order as
  // boost's interval arithmetic, without its mode switch per operation (this runs for every pair
  // of a graph build).
  const Eigen::Index k = tube.k;
  RoundDownward down;
  // [lower, upper] of c0 + coef·r over the box; false when a coordinate it uses is unbounded.
  auto affine = [](double c0, const Eigen::Ref<const Eigen::RowVectorXd>& coef, const Eigen::VectorXd& lo,
                   const Eigen::VectorXd& hi, double& low, double& up) {
    double l = c0, nu = -c0;  // nu = −(upper)
    for (Eigen::Index j = 0; j < coef.size(); ++j) {
      const double m = coef(j);
      if (m == 0.0) continue;
      if (!std::isfinite(lo(j)) || !std::isfinite(hi(j))) return false;
      l += m >= 0 ? m * lo(j) : m * hi(j);
      nu += m >= 0 ? (-m) * hi(j) : (-m) * lo(j);
    }
    low = l;
    up = -nu;
    return true;
  };
  std::vector<double> x_low(static_cast<std::size_t>(k)), x_up(static_cast<std::size_t>(k));
  std::vector<char> x_ok(static_cast<std::size_t>(k));
  for (Eigen::Index a = 0; a < k; ++a) {
    const Eigen::Index c = from.tracked[static_cast<std::size_t>(a)];
    const auto u = static_cast<std::size_t>(a);
    x_ok[u] = affine(from.equilibrium_offset(c), from.equilibrium_map.row(c), ri_lo, ri_hi, x_low[u], x_up[u]);
  }
  for (std::size_t q = 0; q < table.out_a.size(); ++q) {
    double s = 0.0;
    bool ok = true;
    for (Eigen::Index a = 0; a < k && ok; ++a) {
      const double coef = table.out_a[q](a);
      if (coef == 0.0) continue;
      const auto u = static_cast<std::size_t>(a);
      if (!x_ok[u]) ok = false; else s += coef >= 0 ? coef * x_low[u] : coef * x_up[u];
    }
    if (!ok) continue;
    double sj_low = 0.0, sj_up = 0.0;
    if (!affine(0.0, table.out_ar[q].transpose(), rj_lo, rj_hi, sj_low, sj_up)) continue;
    s += sj_low;
    if (s > table.out_b[q]) {
      return fmt::format(
          "the equilibrium x*(r_{0}) lies in S_{0}(r_{0}) and, with w = 0 admissible, its trajectory stays there "
          "forever; it lies outside the closure of S_{1}(r_{1}) (outer row {2})",
          from.name, to.name, q);
    }
  }
  return std::nullopt;
}

std::optional<std::string> equilibrium_witness(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                                               const PairTable& table, const Eigen::VectorXd& ri,
                                               const Eigen::VectorXd& rj, Eigen::VectorXd& witness) {
  auto why = equilibrium_witness_box(from, to, tube, table, ri, ri, rj, rj);
  if (why) {
    const auto tp = tracked_position(from);
    witness = from.equilibrium(ri);
    for (Eigen::Index c = 0; c < from.state_dim(); ++c)
      if (tp[static_cast<std::size_t>(c)] < 0) witness(c) = 0.0;
  }
  return why;
}

ConsistencyResult decide(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube,
                         const PairTable& table, const Eigen::VectorXd& ri, const Eigen::VectorXd& rj,
                         double horizon, const PointAsk& ask) {
  ConsistencyResult res;
  if (table.structural_fail) {
    res.verdict = Consistency::NotConsistent;
    if (ask.reasons) {
      res.reason = table.structural_reason;
      res.explanation.set = DecidingSet::S_to;
    }
    return res;
  }
  if (table.unsupported) {
    res.verdict = Consistency::Unknown;
    if (ask.reasons) res.reason = table.unsupported_reason;
    return res;
  }
  if (ask.inside ? *ask.inside : initial_inside(from, to, ri, ri, rj, rj)) {
    res.verdict = Consistency::Consistent;
    if (ask.reasons) {
      res.reason = fmt::format("S_{0}(r_{0}) lies inside S_{1}(r_{1}) and X_{0}: every state has entered at t* = 0",
                               from.name, to.name);
      res.explanation = explain_initial_inside(RefRange::point(ri, rj));
    }
    return res;
  }
  PointScan ps;
  {
    RoundUpward up;
    if (ask.linear_equilibrium && ask.witnesses && table.eq_fast) {
      // The table's linear rows of the equilibrium witness, as the grid of analyse_pair tests them.
      EquilibriumRows eq(table);
      eq.reset(ri.data());
      if (eq.never_enters(rj.data())) {
        res.verdict = Consistency::NotConsistent;
        if (ask.reasons) {
          res.reason = fmt::format("the equilibrium x*(r_{0}) lies in S_{0}(r_{0}) and, with w = 0 admissible, stays "
                                   "there forever, outside the closure of S_{1}(r_{1})",
                                   from.name, to.name);
          res.explanation = explain_equilibrium(from, to, table, RefRange::point(ri, rj));
        }
        return res;
      }
    }
    ps = scan_point(table, ri.data(), rj.data(), horizon);
  }
  if (ps.entered) {
    res.verdict = Consistency::Consistent;
    res.entry_upper = table.times[ps.entry_sample];
    res.entry_lower = std::min(table.times[ps.first_possible], res.entry_upper);
    if (!ask.reasons) return res;
    res.explanation = explain_entered(from, to, table, RefRange::point(ri, rj), ps.entry_sample);
    res.reason = fmt::format(
        "the tube of S_{0}(r_{0}) lies inside an inner approximation of S_{1}(r_{1}) at t* = {2:.4g} s and inside "
        "X_{0} on [0, t*]; no state can enter before {3:.4g} s",
        from.name, to.name, res.entry_upper, res.entry_lower);
    if (table.split) {
      res.reason += "; " + table.split_note;
      res.inside_at_t_star = false;
    }
    return res;
  }
  if (ask.witnesses) {
    Eigen::VectorXd w;
    if (auto why = equilibrium_witness(from, to, tube, table, ri, rj, w)) {
      res.verdict = Consistency::NotConsistent;
      if (ask.reasons) {
        res.reason = *why;
        res.witness = w;
        res.explanation = explain_equilibrium(from, to, table, RefRange::point(ri, rj));
      }
      return res;
    }
    // The tube only fails X_i from the segment where it first fails: scan from there on.
    const std::size_t from_sample = ps.x_failed ? ps.x_fail_segment : 0;
    if (ask.exit_witness) {
      if (auto ew = exit_witness_box(from, to, tube, table, ri, ri, rj, rj, from_sample, kExitScanSamples)) {
        res.verdict = Consistency::NotConsistent;
        if (ask.reasons) {
          res.reason = ew->reason;
          res.witness = ew->x0;
          res.explanation = explain_exit(from, table, RefRange::point(ri, rj), ew->row, ew->time, ew->excess);
        }
        return res;
      }
    }
  }
  res.verdict = Consistency::Unknown;
  if (!ask.reasons) return res;
  res.explanation = explain_undecided(from, to, tube, table, RefRange::point(ri, rj), horizon,
                                      ps.x_failed ? std::optional<std::size_t>(ps.x_fail_segment) : std::nullopt);
  if (ps.x_failed)
    res.reason = fmt::format(
        "undecided: X_{} could not be shown on [{:.4g}, {:.4g}] s before the tube entered S_{}", from.name,
        table.times[ps.x_fail_segment], table.times[ps.x_fail_segment + 1], to.name);
  else
    res.reason = fmt::format("undecided: the tube did not enter the inner approximation of S_{} by t = {:.4g} s{}", to.name,
                             std::min(horizon, table.times.back()),
                             tube.converged ? " (the tube had converged)" : "");
  return res;
}

}  // namespace detail

ConsistencyResult consistent_switch(const SetpointMode& from, const SetpointMode& to, const Eigen::VectorXd& r_from,
                                    const Eigen::VectorXd& r_to, const ModeTube& tube, const ConsistencyOptions& options) {
  detail::check_pair_inputs(from, to, tube, "consistent_switch");
  detail::check_reference(from, r_from, "consistent_switch");
  detail::check_reference(to, r_to, "consistent_switch");
  const auto table = detail::pair_table(from, to, tube);
  return detail::decide(from, to, tube, *table, r_from, r_to, options.horizon);
}

}  // namespace switchyard::reach
