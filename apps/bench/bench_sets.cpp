// Benchmarks of the sets module (the list). Each reports its flop count next to the
// peak measured in the same run (see bench_peak.cpp).

#include "bench_common.hpp"

#include <switchyard/sets.hpp>

#include <benchmark/benchmark.h>

namespace {

using namespace switchyard;
using switchyard::bench::SplitMix64;

// h_Z(d) for a 10-D zonotope with 30 generators: 30 dot products of length 10 and the center.
void BM_Support_10D_30G(benchmark::State& state) {
  SplitMix64 rng(1);
  const Zonotope z = rng.zonotope(10, 30);
  const Eigen::VectorXd d = rng.matrix(10, 1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(support(z, d));
  }
  bench::report_flops(state, 2.0 * 10 * 31 + 30);
}
BENCHMARK(BM_Support_10D_30G);

void BM_SupportUpper_10D_30G(benchmark::State& state) {
  SplitMix64 rng(1);
  const Zonotope z = rng.zonotope(10, 30);
  const Eigen::VectorXd d = rng.matrix(10, 1);
  for (auto _ : state) benchmark::DoNotOptimize(support_upper(z, d));
  bench::report_flops(state, 2 * (2.0 * 10 * 31 + 30));
}
BENCHMARK(BM_SupportUpper_10D_30G);

// Zonotope ⊆ Box, 8-D, 40 generators, contained (the reach loop's common case).
void BM_ZonotopeInBox_8D_40G(benchmark::State& state) {
  SplitMix64 rng(2);
  const Zonotope z = rng.zonotope(8, 40);
  const Box hull = interval_hull(z);
  const Box outer(hull.lower().array() - 0.01, hull.upper().array() + 0.01);
  for (auto _ : state) {
    const ContainmentResult r = contains(outer, z);
    benchmark::DoNotOptimize(r.verdict);
  }
  bench::report_flops(state, 8.0 * 40 + 16);
}
BENCHMARK(BM_ZonotopeInBox_8D_40G);

// Z <- reduce_girard(A Z ⊕ W, order 5), 6-D, Z and W with 20 generators each (40 -> 30).
void BM_MapSumReduce_6D_20G(benchmark::State& state) {
  SplitMix64 rng(3);
  const Zonotope z = rng.zonotope(6, 20);
  const Zonotope w = rng.zonotope(6, 20);
  const Eigen::MatrixXd A = rng.matrix(6, 6);
  for (auto _ : state) {
    Zonotope r = reduce_order(minkowski_sum(linear_map(A, z), w), 5);
    benchmark::DoNotOptimize(r.generators().data());
  }
  // map: 2 n^2 (m + 1); sum: n; Girard: scores 2 n per generator (40), box n per removed (16).
  bench::report_flops(state, 2.0 * 6 * 6 * 21 + 6 + 2.0 * 6 * 40 + 6.0 * 16);
}
BENCHMARK(BM_MapSumReduce_6D_20G);

// Zonotope ⊆ Zonotope, 3-D, exact through 2 C(10, 2) = 90 facets: inner 6, outer 10 generators.
void BM_ZonotopeInZonotope_3D_Exact(benchmark::State& state) {
  SplitMix64 rng(4);
  const Zonotope outer = rng.zonotope(3, 10);
  const Zonotope inner(outer.center(), 0.1 * rng.matrix(3, 6));
  const ContainmentResult check = contains(outer, inner);
  if (check.method != "facets") state.SkipWithError("expected the facet method");
  for (auto _ : state) {
    const ContainmentResult r = contains(outer, inner);
    benchmark::DoNotOptimize(r.verdict);
  }
  state.SetLabel(check.holds() ? "contained" : "not contained");
}
BENCHMARK(BM_ZonotopeInZonotope_3D_Exact);

// Zonotope ⊆ Zonotope, 6-D via the LP: inner 8, outer 16 generators (2 C(16, 5) = 8736 facets).
void BM_ZonotopeInZonotope_6D_LP(benchmark::State& state) {
  SplitMix64 rng(5);
  const Zonotope outer = rng.zonotope(6, 16);
  const Zonotope inner(outer.center(), 0.05 * rng.matrix(6, 8));
  const ContainmentResult check = contains(outer, inner);
  if (check.method != "lp") state.SkipWithError("expected the LP method");
  for (auto _ : state) {
    const ContainmentResult r = contains(outer, inner);
    benchmark::DoNotOptimize(r.verdict);
  }
  state.SetLabel(check.holds() ? "contained" : (check.verdict == Verdict::Unknown ? "unknown" : "not contained"));
}
BENCHMARK(BM_ZonotopeInZonotope_6D_LP);

}  // namespace
