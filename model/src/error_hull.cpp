#include <switchyard/model/error_hull.hpp>

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace switchyard::model {

IntervalVector error_hull(const reach::SetpointMode& mode, const reach::ModeTube& tube, std::size_t segment) {
  if (segment + 1 >= tube.size())
    throw std::invalid_argument(fmt::format("error_hull: segment {} of a tube with {} samples", segment, tube.size()));
  const Box zb = interval_hull(tube.segment_set(segment));
  const reach::MatrixEnclosure M = tube.segment_map(segment);
  const Eigen::Index k = static_cast<Eigen::Index>(mode.tracked.size());
  IntervalVector e(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Index xi = mode.tracked[static_cast<std::size_t>(i)];
    // x_T ∈ Z ⊕ M (r − r0) and x*_T(r) = offset + E r, so e ∈ Z − offset − E r0 + (M − E)(r − r0).
    Interval v = Interval(zb.lower()(i), zb.upper()(i)) - Interval(mode.equilibrium_offset(xi));
    for (Eigen::Index j = 0; j < mode.reference_dim(); ++j) {
      const double r0 = tube.reference_origin(j);
      v -= Interval(mode.equilibrium_map(xi, j)) * Interval(r0);
      // M(t) − E_T = Φ(t)(shift_T − E_T): exactly 0 when the set moves with the reference,
      // whatever rounding allowance the enclosure of M carries.
      if (tube.S.col(j).isZero(0.0)) continue;
      const Interval mij = Interval(M.mid(i, j)) + Interval(-M.rad(i, j), M.rad(i, j));
      const Interval coef = mij - Interval(mode.equilibrium_map(xi, j));
      if (coef.lower() == 0.0 && coef.upper() == 0.0) continue;
      const double lo = mode.references.lower()(j);
      const double hi = mode.references.upper()(j);
      if (!std::isfinite(lo) || !std::isfinite(hi))
        throw std::invalid_argument(fmt::format(
            "error_hull: mode {}: the tracking error depends on reference coordinate {}, which is unbounded in R_i "
            "(bound R_i, or let the initial set move with the equilibrium)",
            mode.name, j));
      v += coef * (Interval(lo, hi) - Interval(r0));
    }
    e(i) = v;
  }
  return e;
}

}  // namespace switchyard::model
