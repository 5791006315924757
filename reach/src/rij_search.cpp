// Searching R^ij: grid, seed, growing a proven box. docs/reach.md, "R^ij".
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
namespace {
// Faces are pushed to a relative kFaceTolerance of the farthest position proven.
constexpr double kFaceTolerance = 1e-9;
}  // namespace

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

namespace {

// Pushes one face (coordinate l, upper side or lower) of the proven box [lo, hi] outward: to
// face_limit's proposal when scan_box proves it, else to a slightly shorter position, else by
// bisection between the last proven position and the proposal. Returns whether the face is
// settled (see grow_box).
bool push_face(PairSearch& ps, Eigen::VectorXd& lo, Eigen::VectorXd& hi, Eigen::Index l, bool upper) {
  double& v = upper ? hi(l) : lo(l);
  const double limit = upper ? ps.full_hi(l) : ps.full_lo(l);
  if (v == limit) return false;  // (visited again in round 2, where it stays put)
  const double keep = v;
  const double proposal = face_limit(ps.T, ps.box(lo, hi), l, upper, ps.horizon, ps.proven_entry, ps.x_progress);
  double far = upper ? std::min(limit, proposal) : std::max(limit, proposal);
  if (!(upper ? far > keep : far < keep)) return !std::isnan(far);  // no room (or NaN: tried again in round 2)
  // Room below the bisection's tolerance: the face is where it can be pushed to (the tries
  // below would fail at the threshold and the bisection would not start).
  if (std::isfinite(far) && std::abs(far - keep) <= kFaceTolerance * std::max(1.0, std::abs(keep))) return true;
  bool substituted = false;
  if (std::isinf(far)) {
    v = far;
    if (box_proven(ps, lo, hi)) return false;
    // (far is infinite only when the limit is) an unbounded proposal that does not verify:
    // search a finite one below
    far = keep + (upper ? 1.0 : -1.0) * 4.0 * ps.unbounded_cap;
    substituted = true;
  }
  // Not the proposal itself: rows of open sets are strict, and at the threshold they fail.
  for (double f : {1.0 - 1e-12, 1.0 - 1e-9, 1.0 - 1e-6}) {
    v = keep + (far - keep) * f;
    if (box_proven(ps, lo, hi)) return !substituted && std::abs(far - v) <= kFaceTolerance * std::max(1.0, std::abs(v));
  }
  // Bisection to a relative kFaceTolerance of the face position between keep (proven) and far
  // (whose fractions above failed, and so does every position beyond them).
  double good_v = keep, bad_v = far;
  auto converged = [&] { return std::abs(bad_v - good_v) <= kFaceTolerance * std::max(1.0, std::abs(good_v)); };
  for (int it = 0; it < 40 && !converged(); ++it) {
    const double mid = 0.5 * (good_v + bad_v);
    v = mid;
    if (box_proven(ps, lo, hi)) good_v = mid; else bad_v = mid;
  }
  v = good_v;
  return converged();
}

}  // namespace

// The rows are monotone in each face, so face_limit proposes the farthest position in one pass
// over the table. A face is settled once it provably has no room beyond the tolerance: a second
// round, after the other faces grew, cannot move it, because a larger box's faces can only move
// less (its points include the smaller box's, so each row's maximum over it is no smaller).
// Settled are faces with no room, faces accepted within the tolerance of face_limit's proposal
// (the farthest position up to its rounding), and faces whose bisection converged (its bad end
// fails for the larger boxes too). The second round visits only the others (an unbounded
// proposal replaced by a finite one, a proposal accepted at a fraction farther from it, a
// bisection stopped by its iteration cap, NaN).
void grow_box(PairSearch& ps, Eigen::VectorXd& lo, Eigen::VectorXd& hi) {
  std::vector<char> settled(static_cast<std::size_t>(2 * ps.dims), 0);
  for (int round = 0; round < 2; ++round)
    for (Eigen::Index l = 0; l < ps.dims; ++l)
      for (int side = 0; side < 2; ++side) {
        char& done = settled[static_cast<std::size_t>(2 * l + side)];
        if (!done) done = push_face(ps, lo, hi, l, side == 1) ? 1 : 0;
      }
}

}  // namespace switchyard::reach::detail
