// Benchmarks of the reach module (issue 3): an 8-D sound tube over 1000 steps at order <= 10,
// one consistency test once the tube exists, R^ij for a pair of 2-D-reference modes, and the
// throughput of a 50^4 sweep on all cores. Compiled only when the bench program links
// switchyard::reach (its include directory is then on the path).
#if __has_include(<switchyard/reach.hpp>)

#include "bench_common.hpp"

#include <switchyard/reach.hpp>

#include <benchmark/benchmark.h>

#include <limits>
#include <thread>

namespace {

using namespace switchyard;
using namespace switchyard::reach;
using switchyard::bench::SplitMix64;

Eigen::VectorXd v(std::initializer_list<double> x) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(x.size()));
  Eigen::Index i = 0;
  for (double y : x) r(i++) = y;
  return r;
}

// An 8-D error system: A = -2 I + 0.5 S (S from splitmix64, seed 42, row by row; Hurwitz for
// this seed), B = I, W = 0.01 [-1,1]^8; S_0 = two 2-D balls of radius 1 and a 4-D ball of 0.2.
SetpointMode mode8() {
  SplitMix64 rng(42);
  const Eigen::MatrixXd S = rng.matrix(8, 8);
  const Eigen::MatrixXd A = -2.0 * Eigen::MatrixXd::Identity(8, 8) + 0.5 * S;
  const double inf = std::numeric_limits<double>::infinity();
  SetpointMode m{.name = "m8",
                 .state_names = {},
                 .references = Box(v({-1}), v({1})),
                 .equilibrium_offset = Eigen::VectorXd::Zero(8),
                 .equilibrium_map = Eigen::MatrixXd::Zero(8, 1),
                 .tracked = {0, 1, 2, 3, 4, 5, 6, 7},
                 .dynamics = {A, Eigen::MatrixXd::Identity(8, 8),
                              {DisturbancePiece{inf, Zonotope(Eigen::VectorXd::Zero(8), 0.01 * Eigen::MatrixXd::Identity(8, 8))}}},
                 .initial_base = ProductSet(8),
                 .initial_shift = Eigen::MatrixXd::Zero(8, 1),
                 .constraints = ProductSet(8)};
  m.equilibrium_map(0, 0) = 1.0;
  m.initial_base.add({0, 1}, Ball(v({0, 0}), 1.0)).add({2, 3}, Ball(v({0, 0}), 1.0));
  m.initial_base.add({4, 5, 6, 7}, Ball(Eigen::VectorXd::Zero(4), 0.2));
  return m;
}

// Velocity modes shaped like the paper's cruise and ascend (6 tracked coordinates of 8).
SetpointMode velocity_mode(const char* name, Box refs, double sx0, double sx1, double sz0, double sz1, double vxlo,
                           double vzhi) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  A(0, 0) = -1;
  A(1, 1) = -1;
  A.block(2, 2, 4, 4) << -3, 1, 0, 0, 0, -4, 0.5, 0, 0, 0, -5, 1, 0, 0, 0, -6;
  A(0, 2) = 0.1;
  A(1, 4) = 0.1;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6, 2);
  B(0, 0) = 1;
  B(1, 1) = 1;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(8, 2);
  E(1, 0) = 1;
  E(3, 1) = 1;
  const double inf = std::numeric_limits<double>::infinity();
  SetpointMode m{.name = name,
                 .state_names = {},
                 .references = refs,
                 .equilibrium_offset = Eigen::VectorXd::Zero(8),
                 .equilibrium_map = E,
                 .tracked = {1, 3, 4, 5, 6, 7},
                 .dynamics = {A, B,
                              {DisturbancePiece{5.0, Zonotope(Eigen::VectorXd::Zero(2), 0.02 * Eigen::MatrixXd::Identity(2, 2))},
                               DisturbancePiece{inf, Zonotope(Eigen::VectorXd::Zero(2), 0.005 * Eigen::MatrixXd::Identity(2, 2))}}},
                 .initial_base = ProductSet(8),
                 .initial_shift = Eigen::MatrixXd::Zero(8, 2),
                 .constraints = ProductSet(8)};
  m.initial_base.add({1}, Box(v({sx0}), v({sx1}), Boundary::Open));
  m.initial_base.add({3}, Box(v({sz0}), v({sz1}), Boundary::Open));
  m.initial_base.add({4, 5, 6, 7}, Ball(Eigen::VectorXd::Zero(4), 0.2, Boundary::Open));
  m.constraints.add({1}, Box(v({vxlo}), v({6}), Boundary::Open));
  m.constraints.add({3}, Box(v({-6}), v({vzhi}), Boundary::Open));
  return m;
}
SetpointMode cruise() { return velocity_mode("cruise", Box(v({-3, -3}), v({3, 3})), -3.5, 3.5, -3.5, 3.5, -6, 6); }
SetpointMode ascend() { return velocity_mode("ascend", Box(v({2, -3}), v({4, 0})), 1.5, 4.5, -3.5, 0.5, 1, 1); }

// The first figure: a sound tube of an 8-D error system, 1000 steps, order <= 10.
void BM_ReachTube_8D_1000Steps_Order10(benchmark::State& state) {
  const SetpointMode m = mode8();
  TubeOptions o;
  o.step = 0.05;
  o.horizon = 50.0;  // 1000 steps
  o.max_order = 10;
  o.stop_when_converged = false;
  std::size_t gens = 0;
  for (auto _ : state) {
    ModeTube t = mode_tube(m, o);
    gens = static_cast<std::size_t>(t.point_set(t.size() - 1).num_generators());
    benchmark::DoNotOptimize(t.v_box.back().data());
  }
  state.counters["generators"] = static_cast<double>(gens);
  // Per step (k = 8): four k x k x k products, 2 k^3 flops each (three for the enclosure of
  // Φ(t_{n+1}) = anchor × chain, one for the inter-sample factor), and about 24 k^2 for the
  // cumulative sums, the disturbance box and the segment bounds. Not counted: the set-up (the
  // interval exponentials of A δ, of the 16 × 16 augmented matrix and the sub-step factors,
  // ≈ 0.1 ms).
  bench::report_flops(state, 1000.0 * (4 * 2.0 * 8 * 8 * 8 + 24.0 * 8 * 8));
}
BENCHMARK(BM_ReachTube_8D_1000Steps_Order10)->Unit(benchmark::kMillisecond);

// One consistency test once the tube (and the pair's precomputed table) exists.
void BM_ConsistencyTest_CruiseToAscend(benchmark::State& state) {
  const SetpointMode c = cruise(), a = ascend();
  const ModeTube t = mode_tube(c);
  (void)consistent_switch(c, a, v({2, 0}), v({3, -1}), t);  // builds the table once
  SplitMix64 rng(5);
  for (auto _ : state) {
    const Eigen::VectorXd ri = v({2.5 + 0.4 * rng.uni(), -1.0 + 0.9 * rng.uni()});
    const auto r = consistent_switch(c, a, ri, v({3, -1}), t);
    benchmark::DoNotOptimize(r.verdict);
  }
}
BENCHMARK(BM_ConsistencyTest_CruiseToAscend)->Unit(benchmark::kMicrosecond);

// R^ij for one pair of 2-D-reference modes, from scratch (tube, table, grid, product test).
void BM_PairAnalysis_CruiseToAscend(benchmark::State& state) {
  const SetpointMode c = cruise(), a = ascend();
  for (auto _ : state) {
    const ModeTube t = mode_tube(c);
    const auto pa = analyse_pair(c, a, t);
    benchmark::DoNotOptimize(pa.shape);
  }
}
BENCHMARK(BM_PairAnalysis_CruiseToAscend)->Unit(benchmark::kMillisecond);

// A 50 x 50 x 50 x 50 sweep (6.25e6 per-point tests) on all cores.
void BM_Sweep_50x50x50x50(benchmark::State& state) {
  const SetpointMode c = cruise(), a = ascend();
  const ModeTube t = mode_tube(c);
  SweepOptions so;
  so.points = {50};
  so.keep_points = false;
  so.progress = false;
  double rate = 0;
  for (auto _ : state) {
    const auto res = sweep(c, a, t, so);
    rate = res.tests_per_second();
    benchmark::DoNotOptimize(res.consistent);
  }
  state.counters["tests_per_s"] = rate;
  state.counters["threads"] = static_cast<double>(std::thread::hardware_concurrency());
}
BENCHMARK(BM_Sweep_50x50x50x50)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

#endif
