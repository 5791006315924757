// A proven box inside R^ij from the shrunk hull of the consistent grid pairs (inner_box.hpp).
#include "inner_box.hpp"

#include <cmath>

namespace switchyard::reach::detail {

bool target_fixed(const SetpointMode& to) { return to.initial_shift.size() == 0 || to.initial_shift.isZero(0.0); }

bool shrunk_hull_box(PairSearch& ps, const std::vector<Eigen::VectorXd>& good, const Eigen::VectorXd& hlo,
                     const Eigen::VectorXd& hhi, bool rj_whole, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  Eigen::VectorXd centroid = Eigen::VectorXd::Zero(ps.dims);
  for (const auto& g : good) centroid += g;
  centroid /= static_cast<double>(good.size());
  std::size_t best = 0;
  for (std::size_t q = 0; q < good.size(); ++q)
    if ((good[q] - centroid).squaredNorm() < (good[best] - centroid).squaredNorm()) best = q;
  const Eigen::VectorXd c = good[best];
  auto box_at = [&](double s) {
    lo = c + s * (hlo - c);
    hi = c + s * (hhi - c);
    if (rj_whole) {
      lo.tail(ps.mj) = ps.glo.tail(ps.mj);
      hi.tail(ps.mj) = ps.ghi.tail(ps.mj);
    }
  };
  ps.proven_entry = 0;  // a new start: not the boxes proven before
  double good_s = 0.0, bad_s = 1.0;  // (the hull itself, s = 1, failed)
  box_at(good_s);
  if (!box_proven(ps, lo, hi)) return false;
  // Bisection on s; every box tried contains the last proven one (they are nested about c), so
  // the scans may start at its entry.
  for (int it = 0; it < 12; ++it) {
    const double mid = 0.5 * (good_s + bad_s);
    box_at(mid);
    if (box_proven(ps, lo, hi)) good_s = mid; else bad_s = mid;
  }
  box_at(good_s);
  if (!box_proven(ps, lo, hi)) return false;  // (proven before: sets proven_entry again)
  grow_box(ps, lo, hi);
  return true;
}

}  // namespace switchyard::reach::detail
