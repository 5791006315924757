// The non-template part of nonlinear_regulator_mode (nonlinear_plant.hpp).

#include <switchyard/model/nonlinear_plant.hpp>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace switchyard::model::detail {

namespace {

std::string state_label(const reach::SetpointMode& m, Eigen::Index c) {
  if (static_cast<std::size_t>(c) < m.state_names.size()) return m.state_names[static_cast<std::size_t>(c)];
  return fmt::format("x[{}]", c);
}

bool exact_zero(const Interval& x) { return x.lower() == 0.0 && x.upper() == 0.0; }

}  // namespace

void check_nonlinear_sets(const reach::SetpointMode& sets, Eigen::Index n, Eigen::Index m) {
  if (sets.state_dim() != n)
    throw PlantError("mode", fmt::format("expected the mode over the plant's {} states, found an equilibrium offset of {}", n, sets.state_dim()));
  if (sets.reference_dim() != m || sets.equilibrium_map.rows() != n || sets.equilibrium_map.cols() != m)
    throw PlantError("mode", fmt::format("expected {} references (R_i and the {} x {} equilibrium map), found R_i in R^{} and a {} x {} map",
                                         m, n, m, sets.reference_dim(), sets.equilibrium_map.rows(), sets.equilibrium_map.cols()));
  if (sets.dynamics.A.size() != 0)
    throw PlantError("mode", "expected the mode's dynamics.A empty: it is what nonlinear_regulator_mode computes (dynamics.B and "
                             "its pieces may give an additive disturbance on the tracked rows)");
  const auto k = static_cast<Eigen::Index>(sets.tracked.size());
  if (sets.dynamics.B.size() == 0 && !sets.dynamics.disturbance.empty())
    throw PlantError("mode", "expected dynamics.B (tracked rows x disturbance inputs) with the disturbance pieces");
  if (sets.dynamics.B.size() != 0) {
    if (sets.dynamics.B.rows() != k)
      throw PlantError("mode", fmt::format("expected dynamics.B with one row per tracked coordinate ({}), found {} rows", k,
                                           sets.dynamics.B.rows()));
    if (!sets.dynamics.B.allFinite()) throw PlantError("mode", "expected a finite dynamics.B");
    if (sets.dynamics.disturbance.empty())
      throw PlantError("mode", "expected disturbance pieces for the additive disturbance dynamics.B");
  }
  if (sets.tracked.empty()) throw PlantError("tracked", "expected at least one tracked coordinate");
  for (auto c : sets.tracked)
    if (c < 0 || c >= n) throw PlantError("tracked", fmt::format("expected tracked coordinates in [0, {}), found {}", n, c));
}

double reference_origin(const reach::SetpointMode& sets, Eigen::Index j) {
  const double lo = sets.references.lower()(j), hi = sets.references.upper()(j);
  return std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : std::clamp(0.0, lo, hi);
}

bool check_references(const reach::SetpointMode& sets, const IntervalMatrix& sensitivity) {
  Eigen::Index ra = -1, rj = -1;  // the first entry not exactly 0
  for (Eigen::Index a = 0; a < sensitivity.rows() && ra < 0; ++a)
    for (Eigen::Index j = 0; j < sensitivity.cols(); ++j)
      if (!exact_zero(sensitivity(a, j))) {
        ra = a, rj = j;
        break;
      }
  if (ra < 0) return true;
  for (Eigen::Index j = 0; j < sets.reference_dim(); ++j)
    if (!std::isfinite(sets.references.lower()(j)) || !std::isfinite(sets.references.upper()(j)))
      throw PlantError("mode", fmt::format(
                                   "expected a bounded R_i, or a closed loop translation-invariant in r (the remainder must be "
                                   "bounded over all of R_i), but reference {} is unbounded and d/dr_{} of the row of {} is enclosed "
                                   "in [{:.4g}, {:.4g}], not exactly 0, over all states and R_i",
                                   j, rj, state_label(sets, sets.tracked[static_cast<std::size_t>(ra)]), sensitivity(ra, rj).lower(),
                                   sensitivity(ra, rj).upper()));
  return false;
}

NonlinearRegulator finish_nonlinear(const reach::SetpointMode& sets, const Eigen::MatrixXd& jacobian,
                                    const std::function<IntervalVector(const IntervalVector&)>& g_all,
                                    const FixedPointOptions& options, bool translation_invariant) {
  const auto& T = sets.tracked;
  const auto k = static_cast<Eigen::Index>(T.size());
  Eigen::MatrixXd A(k, k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b) A(a, b) = jacobian(T[static_cast<std::size_t>(a)], T[static_cast<std::size_t>(b)]);
  if (!A.allFinite()) throw PlantError("plant", "the closed-loop Jacobian at the equilibrium is not finite");
  const reach::HurwitzProof hp = reach::prove_hurwitz(A);
  if (!hp.proven())
    throw PlantError("K", fmt::format("expected the closed-loop Jacobian over the tracked coordinates at x*(r0) to be Hurwitz; {}",
                                      reach::hurwitz_failure_message(hp)));
  reach::SetpointMode base = sets;
  // An additive disturbance ẋ_T = f_T(x, u) + B w, w ∈ W(t), stays as given: the true error
  // obeys ė = A e + B w + g(e, r), and the fixed point's tubes carry both.
  base.dynamics = sets.dynamics.B.size() != 0 ? reach::ErrorDynamics{A, sets.dynamics.B, sets.dynamics.disturbance}
                                              : reach::ErrorDynamics{A, Eigen::MatrixXd::Zero(k, 0), {}};
  try {
    reach::validate(base);
  } catch (const std::invalid_argument& e) {
    throw PlantError("mode", e.what());
  }
  // Rows with a remainder: those not exactly 0 on the unit box (a row that is linear in the
  // tracked errors, with A's entries exact, gives exactly 0 on any box). A row outside this
  // set that later turns nonzero ends the computation (below), so the choice is never unsound.
  std::vector<Eigen::Index> rows;
  {
    const IntervalVector probe = IntervalVector::Constant(k, Interval(-1.0, 1.0));
    const IntervalVector g = g_all(probe);
    for (Eigen::Index a = 0; a < k; ++a)
      if (!exact_zero(g(a))) rows.push_back(a);
  }
  const RemainderFunction g = [&](const IntervalVector& omega) {
    const IntervalVector all = g_all(omega);
    IntervalVector w(static_cast<Eigen::Index>(rows.size()));
    std::size_t q = 0;
    for (Eigen::Index a = 0; a < k; ++a) {
      if (q < rows.size() && rows[q] == a) {
        w(static_cast<Eigen::Index>(q++)) = all(a);
      } else if (!exact_zero(all(a))) {
        throw PlantError("plant", fmt::format("the row of {} has a remainder on a region but none on the unit box (a nonlinearity "
                                              "that vanishes near 0 exactly is not supported)",
                                              state_label(sets, T[static_cast<std::size_t>(a)])));
      }
    }
    for (Eigen::Index c = 0; c < w.size(); ++c)
      if (!std::isfinite(w(c).lower()) || !std::isfinite(w(c).upper()))
        throw PlantError("plant", fmt::format("the remainder of the row of {} is unbounded: it depends on a free coordinate (not "
                                              "tracked), or the plant is singular on the region",
                                              state_label(sets, T[static_cast<std::size_t>(rows[static_cast<std::size_t>(c)])])));
    return w;
  };
  const auto fixed_point = [&] {
    try {
      return bound_remainder(base, rows, g, options);
    } catch (const PlantError&) {
      throw;  // from the remainder function: it names its field
    } catch (const std::invalid_argument& e) {  // e.g. an error that depends on an unbounded reference
      throw PlantError("mode", e.what());
    }
  };
  NonlinearRegulator out{base, jacobian, hp, fixed_point(), translation_invariant, {}};
  if (!out.remainder.proven) throw PlantError("plant", out.remainder.report);
  out.mode = out.remainder.mode;
  std::string rn;
  for (auto a : rows) rn += (rn.empty() ? "" : ", ") + state_label(sets, T[static_cast<std::size_t>(a)]);
  out.report = fmt::format("closed-loop Jacobian over the tracked coordinates at x*(r0): Hurwitz proven (spectral abscissa about {:.4g})\n"
                           "{}remainder rows: [{}]\n{}\n",
                           hp.abscissa_estimate,
                           translation_invariant ? "closed loop translation-invariant in r (d/dr of the tracked rows exactly 0 over all "
                                                   "states and R_i): the remainder is enclosed at r0 for all of R_i\n"
                                                 : "",
                           rn, out.remainder.report);
  return out;
}

}  // namespace switchyard::model::detail
