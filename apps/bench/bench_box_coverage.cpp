// Named case box-coverage (issue 15, point 2): for every product-shaped pair of a library, the
// product box R_i^ij x R_j^ij that the graph reports against the reference pairs that `sweep`
// proves consistent on a grid over R_i x R_j. Per pair it prints
//   proven    grid pairs proven consistent by the per-point test,
//   inside    the share of those that the reported box contains,
//   volume    a lower bound on the reported box's share of R^ij: its volume over that of the
//             proven pairs' bounding box widened by one grid step on each side (within
//             R_i x R_j), beyond which a failed grid point bounds R^ij when R^ij is a product
//             of intervals (the bound tightens as the grid is refined),
// and per library the smallest of each. Unbounded reference coordinates are swept and
// measured on [-cap, cap], as the graph build explores them.

#include "bench_common.hpp"

#include <switchyard/graph/build.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/graph/synth.hpp>
#include <switchyard/reach/sweep.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace switchyard::bench {
namespace {

struct Coverage {
  std::size_t proven = 0, inside = 0;
  double volume_ratio = 1.0;
};

Box capped(const Box& b, double cap) {
  return Box(b.lower().cwiseMax(-cap), b.upper().cwiseMin(cap));
}

bool contains_point(const Box& b, const Eigen::VectorXd& p) {
  return ((p.array() >= b.lower().array()) && (p.array() <= b.upper().array())).all();
}

// Volume of a box over the coordinates where `over` has positive width (a zero-width
// coordinate, a point reference, contributes a factor 1).
double volume(const Box& b, const Box& over) {
  double v = 1.0;
  for (Eigen::Index k = 0; k < b.dim(); ++k)
    if (over.upper()(k) > over.lower()(k)) v *= std::max(0.0, b.upper()(k) - b.lower()(k));
  return v;
}

Coverage measure(const reach::SetpointMode& from, const reach::SetpointMode& to, const reach::ModeTube& tube,
                 const reach::PairAnalysis& pa, const reach::PairOptions& po, int grid) {
  reach::SweepOptions so;
  so.points = {grid};
  so.unbounded_cap = po.unbounded_cap;
  so.horizon = po.horizon;
  so.progress = false;
  const reach::SweepResult sr = reach::sweep(from, to, tube, so);
  const Box fb = capped(*pa.from_refs, po.unbounded_cap), tb = capped(*pa.to_refs, po.unbounded_cap);
  const Box fr = capped(from.references, po.unbounded_cap), tr = capped(to.references, po.unbounded_cap);
  const Eigen::Index m = from.reference_dim(), mt = to.reference_dim();
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(m + mt, INFINITY), hi = Eigen::VectorXd::Constant(m + mt, -INFINITY);
  Coverage c;
  Eigen::VectorXd rf(m), rt(mt);
  for (std::size_t i = 0; i < sr.total; ++i) {
    if (sr.verdict[i] != reach::Consistency::Consistent) continue;
    sr.point(i, rf, rt);
    ++c.proven;
    if (contains_point(fb, rf) && contains_point(tb, rt)) ++c.inside;
    Eigen::VectorXd p(m + mt);
    p << rf, rt;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (c.proven == 0) return c;
  Eigen::VectorXd rl(m + mt), ru(m + mt), bl(m + mt), bu(m + mt);
  rl << fr.lower(), tr.lower();
  ru << fr.upper(), tr.upper();
  bl << fb.lower(), tb.lower();
  bu << fb.upper(), tb.upper();
  const Box whole(rl, ru), reported(bl, bu);
  Eigen::VectorXd step(m + mt);
  for (Eigen::Index k = 0; k < m + mt; ++k) {
    const auto& axis = sr.axes[static_cast<std::size_t>(k)];
    step(k) = axis.size() > 1 ? axis[1] - axis[0] : 0.0;
  }
  const Box proven((lo - step).cwiseMax(rl), (hi + step).cwiseMin(ru));
  const double vp = volume(proven, whole);
  c.volume_ratio = vp > 0 ? volume(reported, whole) / vp : 1.0;
  return c;
}

void report(const std::string& title, const graph::ModeLibrary& lib, int grid) {
  const graph::BuildOptions bo = graph::BuildOptions::from(lib.analysis);
  const auto t0 = std::chrono::steady_clock::now();
  const graph::BuiltGraph built = graph::build_graph(lib, bo);
  const std::size_t n = lib.modes.size();
  std::vector<reach::ModeTube> tubes;
  for (const auto& m : lib.modes) tubes.push_back(reach::mode_tube(m, bo.tube));
  std::printf("\n%s: %zu modes, grid %d per reference axis\n", title.c_str(), n, grid);
  std::printf("  %-28s %8s %8s %9s\n", "pair", "proven", "inside", "volume >=");
  std::size_t pairs = 0;
  double worst_inside = 1.0, worst_volume = INFINITY;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const reach::PairAnalysis& pa = built.pairs[i * n + j];
      if (pa.shape != reach::ProductShape::Product || !pa.from_refs || !pa.to_refs) continue;
      const Coverage c = measure(lib.modes[i], lib.modes[j], tubes[i], pa, bo.pair, grid);
      ++pairs;
      const double inside = c.proven ? static_cast<double>(c.inside) / static_cast<double>(c.proven) : 1.0;
      worst_inside = std::min(worst_inside, inside);
      worst_volume = std::min(worst_volume, c.volume_ratio);
      const std::string name = lib.modes[i].name + " -> " + lib.modes[j].name;
      std::printf("  %-28s %8zu %7.1f%% %8.1f%%\n", name.c_str(), c.proven, 100 * inside, 100 * c.volume_ratio);
    }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  %zu product pairs; smallest inside %.1f%%, smallest volume bound %.1f%% (%.1f s)\n", pairs,
              100 * worst_inside, pairs ? 100 * worst_volume : 100.0, s);
}

}  // namespace

int run_box_coverage() {
  const std::string src = SWITCHYARD_BENCH_SOURCE_DIR;
  report("helicopter", graph::load_library(src + "/apps/helicopter/helicopter.toml"), 9);
  report("examples/three-modes.toml", graph::load_library(src + "/examples/three-modes.toml"), 41);
  for (std::uint64_t seed : {1, 2, 3}) {
    graph::ModeLibrary lib = graph::synthetic_library(12, seed);
    report("synth --modes 12 --seed " + std::to_string(seed), lib, 5);
  }
  return 0;
}

}  // namespace switchyard::bench
