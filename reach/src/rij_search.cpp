// Searching R^ij: the grid and the seed (the growth of a proven box: box_growth.cpp). docs/reach.md, "R^ij".
#include "rij_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <variant>

#include "fast_paths.hpp"
#include "internal.hpp"
#include "point_scan.hpp"

namespace switchyard::reach::detail {
bool box_proven(PairSearch& ps, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  RoundUpward up;
  const BoxScan bs = ps.scan(lo, hi);
  if (bs.entered) ps.proven_entry = bs.entry_sample;
  return bs.entered;
}

GridSize grid_size(const PairSearch& ps, const PairOptions& options) {
  int N = options.grid_points;
  while (std::pow(static_cast<double>(N), static_cast<double>(ps.dims)) > static_cast<double>(options.grid_budget) && N > 2)
    --N;
  if (N > 3 && N % 2 == 0) --N;  // odd: the grid contains the centre of the box
  GridSize g{N, 1};
  for (Eigen::Index l = 0; l < ps.dims; ++l) g.total *= static_cast<std::size_t>(N);
  return g;
}

// Grid point idx has r_i in its first mi digits (base N) and r_j in the rest. The scan goes r_i
// by r_i: where the tube leaves X_i and the tube terms of the entry rows depend on r_i alone, so
// they are found once per r_i value and serve each of its r_j (EntryScanner, the same answers
// as scan_point). Points whose equilibrium provably never enters S_j are passed first
// (EquilibriumRows, the same test as consistent_switch's).
std::vector<Eigen::VectorXd> consistent_grid_points(const PairSearch& ps, const GridSize& g) {
  const PairTable& T = ps.T;
  const Eigen::Index mi = ps.mi, dims = ps.dims;
  const int N = g.per_axis;
  const auto n = static_cast<std::size_t>(N);
  std::size_t ri_count = 1;
  for (Eigen::Index l = 0; l < mi; ++l) ri_count *= n;
  const std::size_t rj_count = g.total / ri_count;
  const FastPaths fast = fast_paths();
  RoundUpward up;
  // The N values of each coordinate, once.
  Eigen::MatrixXd values(N, dims);
  for (Eigen::Index l = 0; l < dims; ++l)
    for (int q = 0; q < N; ++q)
      values(q, l) = std::clamp(ps.glo(l) + (ps.ghi(l) - ps.glo(l)) * static_cast<double>(q) / static_cast<double>(N - 1),
                                ps.glo(l), ps.ghi(l));
  std::vector<std::size_t> found;  // grid indices of the consistent points
  EntryScanner scanner(T);
  EquilibriumRows equilibrium(T);
  const bool filter = T.eq_fast && fast.equilibrium_filter;
  Eigen::VectorXd p(dims);
  auto set_point = [&](std::size_t idx) {  // p = grid point idx
    for (Eigen::Index l = 0; l < dims; ++l) {
      p(l) = values(static_cast<Eigen::Index>(idx % n), l);
      idx /= n;
    }
  };
  std::size_t x_fail = 0;
  for (std::size_t ri_idx = 0; ri_idx < ri_count; ++ri_idx) {
    bool started = false;
    for (std::size_t rj_idx = 0; rj_idx < rj_count; ++rj_idx) {
      const std::size_t idx = ri_idx + ri_count * rj_idx;
      set_point(idx);
      if (filter) {
        if (rj_idx == 0) equilibrium.reset(p.data());
        if (equilibrium.never_enters(p.data() + mi)) continue;
      }
      if (!started) {
        // Other targets of this tube may have met this r_i already (their grids share values).
        const auto known = T.x->failures.find(p.data(), mi);
        x_fail = known ? *known : first_x_failure(T, p.data(), T.x->whole);
        if (!known) T.x->failures.insert(p.data(), mi, x_fail);
        scanner.reset(p.data(), x_fail);
        started = true;
      }
      const bool entered = fast.entry_scanner ? scanner.entered(p.data() + mi, ps.horizon)
                                              : scan_point(T, p.data(), p.data() + mi, ps.horizon, {&x_fail, false}).entered;
      if (entered) found.push_back(idx);
    }
  }
  // In grid index order, each point rebuilt from its digits (the values it was scanned at).
  std::sort(found.begin(), found.end());
  std::vector<Eigen::VectorXd> good;
  good.reserve(found.size());
  for (std::size_t idx : found) {
    set_point(idx);
    good.push_back(p);
  }
  return good;
}

std::optional<Eigen::VectorXd> equilibrium_seed(const PairSearch& ps) {
  const Eigen::Index mi = ps.mi, mj = ps.mj;
  if (mi == 0) return std::nullopt;
  const Eigen::VectorXd rj_mid = (ps.glo.tail(mj) + ps.ghi.tail(mj)) * 0.5;
  const auto tp = tracked_position(ps.from);
  std::vector<Eigen::Index> rows;
  std::vector<double> target;
  for (const auto& e : ps.to.initial_base.blocks()) {
    Eigen::VectorXd c;
    if (const auto* b = std::get_if<Box>(&e.set)) {
      c = Eigen::VectorXd::Constant(b->dim(), std::numeric_limits<double>::quiet_NaN());
      for (Eigen::Index l = 0; l < b->dim(); ++l)
        if (std::isfinite(b->lower()(l)) && std::isfinite(b->upper()(l))) c(l) = 0.5 * (b->lower()(l) + b->upper()(l));
    } else if (const auto* z = std::get_if<Ball>(&e.set)) {
      c = z->center();
    } else if (const auto* zz = std::get_if<Zonotope>(&e.set)) {
      c = zz->center();
    } else {
      continue;
    }
    for (std::size_t l = 0; l < e.coords.size(); ++l) {
      const Eigen::Index x = e.coords[l];
      const double v = c(static_cast<Eigen::Index>(l));
      if (std::isnan(v) || tp[static_cast<std::size_t>(x)] < 0) continue;
      rows.push_back(x);
      target.push_back(v + (mj > 0 ? ps.to.initial_shift.row(x).dot(rj_mid) : 0.0));
    }
  }
  if (rows.empty()) return std::nullopt;
  Eigen::MatrixXd Ei(static_cast<Eigen::Index>(rows.size()), mi);
  Eigen::VectorXd bi(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t q = 0; q < rows.size(); ++q) {
    Ei.row(static_cast<Eigen::Index>(q)) = ps.from.equilibrium_map.row(rows[q]);
    bi(static_cast<Eigen::Index>(q)) = target[q] - ps.from.equilibrium_offset(rows[q]);
  }
  Eigen::VectorXd ri = Ei.completeOrthogonalDecomposition().solve(bi);
  for (Eigen::Index l = 0; l < mi; ++l) ri(l) = std::isfinite(ri(l)) ? std::clamp(ri(l), ps.glo(l), ps.ghi(l)) : ps.glo(l);
  Eigen::VectorXd seed(ps.dims);
  seed << ri, rj_mid;
  return seed;
}

}  // namespace switchyard::reach::detail
