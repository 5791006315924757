// The named case "zonotope-loop" of BENCHMARKS.md: 1000 steps of Z <- reduce(A Z ⊕ W, order 5)
// with splitmix64(42) inputs, then hull / containment / 2-D vertices timings.

#include "bench_common.hpp"

#include <switchyard/sets.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>
#include <ctime>

namespace switchyard::bench {

namespace {
// Thread CPU time (robust on a shared machine; equal to wall time on an idle one).
struct Clock {
  using duration = std::chrono::nanoseconds;
  using time_point = std::chrono::time_point<Clock, duration>;
  static time_point now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return time_point(duration(static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec));
  }
};
double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }
}  // namespace

int run_zonotope_loop() {
  SplitMix64 rng(42);
  const Eigen::VectorXd c0 = rng.matrix(6, 1);
  const Eigen::MatrixXd G0 = rng.matrix(6, 20);
  const Eigen::MatrixXd S = rng.matrix(6, 6);
  const double s_inf = S.cwiseAbs().rowwise().sum().maxCoeff();
  const Eigen::MatrixXd A = 0.99 * (Eigen::MatrixXd::Identity(6, 6) + 0.1 * S) / (1 + 0.1 * s_inf);
  const Zonotope W(Eigen::VectorXd::Zero(6), 0.01 * rng.matrix(6, 6));
  constexpr int kSteps = 1000, kRuns = 5;

  // Total: fastest of 5 runs without inner timers. Split: a separate run with a timer per phase.
  double best_total = 1e30;
  Zonotope Z(c0, G0);
  for (int run = 0; run < kRuns; ++run) {
    Zonotope z(c0, G0);
    const auto t0 = Clock::now();
    for (int k = 0; k < kSteps; ++k) z = reduce_order(minkowski_sum(linear_map(A, z), W), 5);
    best_total = std::min(best_total, ms(Clock::now() - t0));
    Z = z;
  }
  // Split: record the inputs of every phase from one run, then time each phase alone, 1000
  // times on the inputs of step 500 (in cache, as in the loop; one clock pair per phase).
  std::vector<Zonotope> in_map, in_sum, in_red;
  {
    Zonotope z(c0, G0);
    for (int k = 0; k < kSteps; ++k) {
      in_map.push_back(z);
      in_sum.push_back(linear_map(A, z));
      in_red.push_back(minkowski_sum(in_sum.back(), W));
      z = reduce_order(in_red.back(), 5);
    }
  }
  double best_map = 1e30, best_sum = 1e30, best_red = 1e30;
  for (int run = 0; run < kRuns; ++run) {
    auto t0 = Clock::now();
    for (int k = 0; k < kSteps; ++k) {
      Zonotope m = linear_map(A, in_map[500]);
      benchmark::DoNotOptimize(m.generators().data());
    }
    best_map = std::min(best_map, ms(Clock::now() - t0));
    t0 = Clock::now();
    for (int k = 0; k < kSteps; ++k) {
      Zonotope m = minkowski_sum(in_sum[500], W);
      benchmark::DoNotOptimize(m.generators().data());
    }
    best_sum = std::min(best_sum, ms(Clock::now() - t0));
    t0 = Clock::now();
    for (int k = 0; k < kSteps; ++k) {
      Zonotope m = reduce_order(in_red[500], 5);
      benchmark::DoNotOptimize(m.generators().data());
    }
    best_red = std::min(best_red, ms(Clock::now() - t0));
  }

  // 1000 times each: interval hull; containment in the hull inflated / shrunk by 0.1 %.
  constexpr int kReps = 1000;
  double t_hull = 1e30, t_in = 1e30, t_out = 1e30, t_vert = 1e30;
  Box hull = interval_hull(Z);
  const Eigen::VectorXd mid = 0.5 * hull.lower() + 0.5 * hull.upper();
  const Eigen::VectorXd rad = 0.5 * hull.upper() - 0.5 * hull.lower();
  const Box inflated(mid - 1.001 * rad, mid + 1.001 * rad), shrunk(mid - 0.999 * rad, mid + 0.999 * rad);
  bool all_in = true, all_out = true;
  std::size_t nverts = 0;
  for (int run = 0; run < kRuns; ++run) {
    auto t0 = Clock::now();
    for (int k = 0; k < kReps; ++k) {
      hull = interval_hull(Z);
      benchmark::DoNotOptimize(hull.lower().data());
    }
    t_hull = std::min(t_hull, ms(Clock::now() - t0));
    t0 = Clock::now();
    for (int k = 0; k < kReps; ++k) all_in = contains(inflated, Z).holds() && all_in;
    t_in = std::min(t_in, ms(Clock::now() - t0));
    t0 = Clock::now();
    for (int k = 0; k < kReps; ++k) all_out = contains(shrunk, Z).verdict == Verdict::NotContained && all_out;
    t_out = std::min(t_out, ms(Clock::now() - t0));
    t0 = Clock::now();
    for (int k = 0; k < kReps; ++k) {
      const auto v = vertices_2d(project(Z, {0, 1}));
      nverts = v.size();
      benchmark::DoNotOptimize(v.data());
    }
    t_vert = std::min(t_vert, ms(Clock::now() - t0));
  }

  std::printf("\n== zonotope-loop (BENCHMARKS.md), fastest of %d runs, one thread, thread CPU time ==\n", kRuns);
  std::printf("1000 steps Z = reduce_girard(A Z + W, 5):   %.3f ms total (%.0f ns/step)\n", best_total, best_total * 1e3);
  std::printf("  split (each phase alone, 1000 x the inputs of step 500): linear map %.3f ms, Minkowski sum %.3f ms, reduce %.3f ms\n", best_map, best_sum, best_red);
  std::printf("final generators: %ld\n", static_cast<long>(Z.num_generators()));
  std::printf("checksum: ||c||_1 = %.17g, ||G||_F = %.17g\n", Z.center().lpNorm<1>(), Z.generators().norm());
  std::printf("interval hull:                     %.1f ns each\n", t_hull * 1e6 / kReps);
  std::printf("Z in hull inflated 0.1%% (holds: %s):  %.1f ns each\n", all_in ? "yes" : "NO", t_in * 1e6 / kReps);
  std::printf("Z in hull shrunk 0.1%% (fails: %s):    %.1f ns each\n", all_out ? "yes" : "NO", t_out * 1e6 / kReps);
  std::printf("2-D projection (0,1) + exact vertices (%zu): %.1f ns each\n", nverts, t_vert * 1e6 / kReps);
  const double flops_step = 2.0 * 6 * 6 * 31 + 6 + 2.0 * 6 * 36 + 6.0 * 12;
  std::printf("flops/step ~ %.0f: at the build ISA's peak (%.1f GFLOP/s) the loop costs %.3f ms\n", flops_step,
              peak().baseline_gflops, flops_step * kSteps / peak().baseline_gflops * 1e-6);
  return (all_in && all_out) ? 0 : 1;
}

}  // namespace switchyard::bench
