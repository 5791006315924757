// Named case box-coverage (issue 15, point 2): for every product-shaped pair of a library, the
// product box B = R_i^ij x R_j^ij that the graph reports against the reference pairs that the
// per-point decision (`sweep`) proves consistent on a grid over R_i x R_j near B.
// docs/reach.md, "How large the R^ij boxes are", defines the figure:
//   the grid: per reference axis, B's two faces and points a step h = (capped width of R) /
//             (N - 1) apart outward from each face, up to R's end (pairs of 1-D references) or
//             for 4 steps (up to 4 coordinates) or 1 step (more); R's end when it is nearer;
//             B's midpoint; for 1-D references also the points of B at step h;
//   allowed:  a box whose faces are grid values and whose grid points are all proven;
//   ratio:    vol(B) / the largest vol of an allowed box containing B (B itself is a grid box,
//             allowed when the per-point decision proves its grid points, as soundness says);
//   centre:   vol(B) / the largest vol of an allowed box containing B's centre (B's midpoint is
//             on every axis): also a box that trades one face of B for another counts.
// Per pair it prints the grid points swept, the points of B the point test does not prove
// (expected 0), and the ratio; per library the pairs at >= 90 % and the smallest ratio.
// R_i stands for the part of it where Assumption 1 is proven, when the graph restricted its
// boxes to it. Unbounded reference coordinates are measured on [-cap, cap], as the graph build
// explores them.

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
  std::size_t points = 0;
  std::size_t unproven_in_box = 0;
  double ratio = 1.0;         // against the largest allowed box containing B
  double ratio_centre = 1.0;  // against the largest allowed box containing B's centre
};

// One axis of the grid: its values (increasing) and where B's faces are among them.
struct Axis {
  std::vector<double> values;
  std::size_t face_lo = 0, face_hi = 0, centre = 0;
};

// R's end inside the cap (an open end moved inside as the graph's closed_inside does).
double window_end(double end, double cap, bool open, bool upper) {
  double v = upper ? std::min(end, cap) : std::max(end, -cap);
  if (open && v == end) v = std::nextafter(v, upper ? -INFINITY : INFINITY);
  return v;
}

// interior: also the points of B at step h (a cross-check of the point test inside B), else
// only B's faces; steps: how many steps of h outward from each face (R's end closes the axis
// when it is nearer).
Axis make_axis(double rlo, double rhi, double blo, double bhi, int n, bool interior, int steps) {
  Axis a;
  blo = std::clamp(blo, rlo, rhi);
  bhi = std::clamp(bhi, rlo, rhi);
  if (!(rhi > rlo)) {
    a.values = {blo};
    return a;
  }
  const double h = (rhi - rlo) / (n - 1), gap = h * 1e-2;
  std::vector<double> below;
  int k = 1;
  for (; k <= steps && blo - k * h > rlo + gap; ++k) below.push_back(blo - k * h);
  if (blo > rlo && k <= steps) below.push_back(rlo);
  a.values.assign(below.rbegin(), below.rend());
  a.face_lo = a.values.size();
  a.values.push_back(blo);
  const double mid = 0.5 * (blo + bhi);
  for (double v = blo + h; interior && v < bhi - gap; v += h) {
    if (v > mid && a.values.back() < mid) a.values.push_back(mid);
    a.values.push_back(v);
  }
  if (mid > a.values.back() && mid < bhi) a.values.push_back(mid);
  if (bhi > blo) a.values.push_back(bhi);
  a.face_hi = a.values.size() - 1;
  a.centre = static_cast<std::size_t>(std::find(a.values.begin(), a.values.end(), bhi > blo ? mid : blo) - a.values.begin());
  k = 1;
  for (; k <= steps && bhi + k * h < rhi - gap; ++k) a.values.push_back(bhi + k * h);
  if (rhi > bhi && k <= steps) a.values.push_back(rhi);
  return a;
}

// Counts of unproven points in boxes of the grid, from N-d inclusive prefix sums.
struct BadCounts {
  std::vector<std::size_t> dims, stride;
  std::vector<long> sum;
  BadCounts(const std::vector<Axis>& axes, const std::vector<char>& bad) {
    const std::size_t D = axes.size();
    dims.resize(D);
    stride.assign(D, 1);
    for (std::size_t l = 0; l < D; ++l) dims[l] = axes[l].values.size();
    for (std::size_t l = D - 1; l-- > 0;) stride[l] = stride[l + 1] * dims[l + 1];
    sum.assign(bad.begin(), bad.end());
    for (std::size_t l = 0; l < D; ++l)
      for (std::size_t i = 0; i < sum.size(); ++i)
        if ((i / stride[l]) % dims[l] > 0) sum[i] += sum[i - stride[l]];
  }
  // Unproven points in the index box [a, b] (inclusion and exclusion over its corners).
  long in_box(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b) const {
    const std::size_t D = dims.size();
    long total = 0;
    for (std::size_t s = 0; s < (std::size_t{1} << D); ++s) {
      std::size_t idx = 0;
      int sign = 1;
      bool zero = false;
      for (std::size_t l = 0; l < D && !zero; ++l) {
        if (s >> l & 1U) {
          if (a[l] == 0) zero = true; else idx += (a[l] - 1) * stride[l];
          sign = -sign;
        } else {
          idx += b[l] * stride[l];
        }
      }
      if (!zero) total += sign * sum[idx];
    }
    return total;
  }
};

double grid_volume(const std::vector<Axis>& axes, const std::vector<std::size_t>& a, const std::vector<std::size_t>& b) {
  double v = 1.0;
  for (std::size_t l = 0; l < axes.size(); ++l)
    if (axes[l].values.size() > 1) v *= axes[l].values[b[l]] - axes[l].values[a[l]];
  return v;
}

// The largest volume of an allowed grid box whose index box contains [a0, b0] (B, or B's
// centre); 0 when [a0, b0] itself is not allowed. Depth first over the axes, each axis's faces
// moved out while the box (later axes at [a0, b0]) stays allowed: a box containing one that is
// not allowed is not allowed either, so the search stops there.
void search_boxes(const std::vector<Axis>& axes, const BadCounts& bc, std::size_t l, std::vector<std::size_t>& a,
                  std::vector<std::size_t>& b, const std::vector<std::size_t>& a0, const std::vector<std::size_t>& b0,
                  double& best) {
  if (l == axes.size()) {
    best = std::max(best, grid_volume(axes, a, b));
    return;
  }
  for (std::size_t ka = 0; ka <= a0[l]; ++ka) {
    a[l] = a0[l] - ka;
    b[l] = b0[l];
    if (bc.in_box(a, b) != 0) break;
    for (std::size_t hi = b0[l]; hi < axes[l].values.size(); ++hi) {
      b[l] = hi;
      if (bc.in_box(a, b) != 0) break;
      search_boxes(axes, bc, l + 1, a, b, a0, b0, best);
    }
  }
  a[l] = a0[l];
  b[l] = b0[l];
}

double largest_allowed(const std::vector<Axis>& axes, const BadCounts& bc, bool around_centre) {
  std::vector<std::size_t> a0(axes.size()), b0(axes.size());
  for (std::size_t l = 0; l < axes.size(); ++l) {
    a0[l] = around_centre ? axes[l].centre : axes[l].face_lo;
    b0[l] = around_centre ? axes[l].centre : axes[l].face_hi;
  }
  std::vector<std::size_t> a = a0, b = b0;
  double best = 0.0;
  search_boxes(axes, bc, 0, a, b, a0, b0, best);
  return best;
}

// The grid's reach beyond B's faces, in steps of h: all of R for pairs of 1-D references, 4
// steps up to 4 coordinates, 1 step above (so that the grid stays near 10^4 points per pair).
int neighbourhood_steps(Eigen::Index dims) { return dims <= 2 ? 1 << 20 : dims <= 4 ? 4 : 1; }

// Pi, Pj: the references of the two modes that the graph uses (R_i, or its part where
// Assumption 1 is proven).
Coverage measure(const reach::SetpointMode& from, const reach::SetpointMode& to, const reach::ModeTube& tube,
                 const reach::PairAnalysis& pa, const reach::PairOptions& po, int n, const Box& Pi, const Box& Pj) {
  const Eigen::Index mi = from.reference_dim(), mj = to.reference_dim();
  std::vector<Axis> axes;
  for (Eigen::Index L = 0; L < mi + mj; ++L) {
    const Box& R = L < mi ? Pi : Pj;
    const Box& B = L < mi ? *pa.from_refs : *pa.to_refs;
    const Eigen::Index k = L < mi ? L : L - mi;
    const bool open = R.boundary() == Boundary::Open;
    const double rlo = window_end(R.lower()(k), po.unbounded_cap, open, false);
    const double rhi = window_end(R.upper()(k), po.unbounded_cap, open, true);
    axes.push_back(make_axis(rlo, rhi, std::max(B.lower()(k), -po.unbounded_cap), std::min(B.upper()(k), po.unbounded_cap), n,
                             mi + mj <= 2, neighbourhood_steps(mi + mj)));
  }
  reach::SweepOptions so;
  for (const Axis& a : axes) so.axes.push_back(a.values);
  so.unbounded_cap = po.unbounded_cap;
  so.horizon = po.horizon;
  so.progress = false;
  const reach::SweepResult sr = reach::sweep(from, to, tube, so);
  std::vector<char> bad(sr.total);
  for (std::size_t i = 0; i < sr.total; ++i) bad[i] = sr.verdict[i] != reach::Consistency::Consistent;
  const BadCounts bc(axes, bad);
  Coverage c;
  c.points = sr.total;
  std::vector<std::size_t> a(axes.size()), b(axes.size());
  for (std::size_t l = 0; l < axes.size(); ++l) {
    a[l] = axes[l].face_lo;
    b[l] = axes[l].face_hi;
  }
  c.unproven_in_box = static_cast<std::size_t>(bc.in_box(a, b));
  const double mine = grid_volume(axes, a, b);
  const double best = largest_allowed(axes, bc, false), around = largest_allowed(axes, bc, true);
  c.ratio = best > 0 ? mine / best : (c.unproven_in_box ? 0.0 : 1.0);
  c.ratio_centre = around > 0 ? mine / around : (c.unproven_in_box ? 0.0 : 1.0);
  return c;
}

void report(const std::string& title, const graph::ModeLibrary& lib, int grid, bool every_pair) {
  const graph::BuildOptions bo = graph::BuildOptions::from(lib.analysis);
  const auto t0 = std::chrono::steady_clock::now();
  const graph::BuiltGraph built = graph::build_graph(lib, bo);
  const std::size_t n = lib.modes.size();
  std::vector<reach::ModeTube> tubes;
  for (const auto& m : lib.modes) tubes.push_back(reach::mode_tube(m, bo.tube));
  auto proven = [&](std::size_t m) -> const Box& {
    const auto& a1 = built.graph.assumption1;
    return m < a1.size() && a1[m].references ? *a1[m].references : lib.modes[m].references;
  };
  std::printf("\n%s: %zu modes, N = %d per reference axis\n", title.c_str(), n, grid);
  std::printf("  %-28s %8s %9s %8s %8s\n", "pair", "points", "unproven", "ratio", "centre");
  std::size_t pairs = 0, good = 0;
  double worst = INFINITY, worst_centre = INFINITY;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const reach::PairAnalysis& pa = built.pairs[i * n + j];
      if (pa.shape != reach::ProductShape::Product || !pa.from_refs || !pa.to_refs) continue;
      const Coverage c = measure(lib.modes[i], lib.modes[j], tubes[i], pa, bo.pair, grid, proven(i), proven(j));
      ++pairs;
      if (std::min(c.ratio, c.ratio_centre) >= 0.9) ++good;
      worst = std::min(worst, c.ratio);
      worst_centre = std::min(worst_centre, c.ratio_centre);
      const std::string name = lib.modes[i].name + " -> " + lib.modes[j].name;
      if (every_pair || std::min(c.ratio, c.ratio_centre) < 0.9)
        std::printf("  %-28s %8zu %9zu %7.1f%% %7.1f%%\n", name.c_str(), c.points, c.unproven_in_box, 100 * c.ratio,
                    100 * c.ratio_centre);
    }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  %zu product pairs, %zu at >= 90%% (both); smallest ratio %.1f%%, against the centre's %.1f%% (%.1f s)\n",
              pairs, good, pairs ? 100 * worst : 100.0, pairs ? 100 * worst_centre : 100.0, s);
}

}  // namespace

int run_box_coverage() {
  const std::string src = SWITCHYARD_BENCH_SOURCE_DIR;
  report("helicopter", graph::load_library(src + "/apps/helicopter/helicopter.toml"), 33, true);
  report("examples/three-modes.toml", graph::load_library(src + "/examples/three-modes.toml"), 41, true);
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    graph::ModeLibrary lib = graph::synthetic_library(50, seed);
    report("synth --modes 50 --seed " + std::to_string(seed), lib, 33, false);
  }
  return 0;
}

}  // namespace switchyard::bench
