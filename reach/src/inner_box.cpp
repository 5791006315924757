// A proven box inside R^ij from the shrunk hull of the consistent grid pairs (inner_box.hpp).
#include "inner_box.hpp"

#include <cmath>

namespace switchyard::reach::detail {

bool target_fixed(const SetpointMode& to) { return to.initial_shift.size() == 0 || to.initial_shift.isZero(0.0); }

std::vector<Eigen::VectorXd> ri_grid_points(const PairSearch& ps, const PairOptions& options, GridSize& grid) {
  PairSearch q = ps;
  const Eigen::VectorXd mid = 0.5 * (ps.glo.tail(ps.mj) + ps.ghi.tail(ps.mj));
  q.glo.tail(ps.mj) = mid;
  q.ghi.tail(ps.mj) = mid;
  int N = 2;
  while (std::pow(static_cast<double>(N + 1), static_cast<double>(ps.mi)) <= static_cast<double>(options.grid_budget)) ++N;
  if (N > 3 && N % 2 == 0) --N;  // odd: the grid contains the centre
  grid = GridSize{N, 1};
  for (Eigen::Index l = 0; l < ps.mi; ++l) grid.total *= static_cast<std::size_t>(N);
  return consistent_grid_points(q, grid);
}

std::size_t nearest_to_centroid(const std::vector<Eigen::VectorXd>& good) {
  Eigen::VectorXd centroid = Eigen::VectorXd::Zero(good.front().size());
  for (const auto& g : good) centroid += g;
  centroid /= static_cast<double>(good.size());
  std::size_t best = 0;
  for (std::size_t q = 0; q < good.size(); ++q)
    if ((good[q] - centroid).squaredNorm() < (good[best] - centroid).squaredNorm()) best = q;
  return best;
}

bool shrunk_hull_box(PairSearch& ps, const std::vector<Eigen::VectorXd>& good, const Eigen::VectorXd& hlo,
                     const Eigen::VectorXd& hhi, bool rj_whole, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  const Eigen::VectorXd c = good[nearest_to_centroid(good)];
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
