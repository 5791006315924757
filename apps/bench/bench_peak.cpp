// Peak floating-point rate of one core: independent multiply-add chains long enough to hide
// the latency, for the build's baseline ISA and, where the CPU has them, FMA3 and AVX-512.

#include "bench_common.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>

// The AVX code paths only run after __builtin_cpu_supports; no vector crosses a call boundary.
#pragma GCC diagnostic ignored "-Wpsabi"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace switchyard::bench {

namespace {

// Thread CPU time, like Google Benchmark's "CPU" column: on a loaded machine wall time would
// count the time the thread waits for a core.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double seconds_since(double t0) { return thread_seconds() - t0; }

constexpr long kIters = 20'000'000;

#if defined(__x86_64__)
// SSE2: 12 chains of x = x * a + b on 2 doubles (mul and add are separate instructions): 4 flops
// per chain and iteration.
double baseline_rate() {
  __m128d x[12];
  for (int k = 0; k < 12; ++k) x[k] = _mm_set1_pd(1.0 + k * 1e-3);
  const __m128d a = _mm_set1_pd(0.999999), b = _mm_set1_pd(1e-6);
  double s = 1e30;  // fastest of 5
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = thread_seconds();
    for (long i = 0; i < kIters; ++i)
      for (int k = 0; k < 12; ++k) {
        x[k] = _mm_add_pd(_mm_mul_pd(x[k], a), b);
        __asm__ volatile("" : "+x"(x[k]));
      }
    s = std::min(s, seconds_since(t0));
  }
  double sink = 0;
  for (auto& v : x) sink += _mm_cvtsd_f64(v);
  benchmark::DoNotOptimize(sink);
  return 12.0 * 4 * static_cast<double>(kIters) / s * 1e-9;
}

__attribute__((target("avx2,fma"))) double fma_rate() {
  __m256d x[12];
  for (int k = 0; k < 12; ++k) x[k] = _mm256_set1_pd(1.0 + k * 1e-3);
  const __m256d a = _mm256_set1_pd(0.999999), b = _mm256_set1_pd(1e-6);
  double s = 1e30;  // fastest of 5
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = thread_seconds();
    for (long i = 0; i < kIters; ++i)
      for (int k = 0; k < 12; ++k) {
        x[k] = _mm256_fmadd_pd(x[k], a, b);
        __asm__ volatile("" : "+x"(x[k]));
      }
    s = std::min(s, seconds_since(t0));
  }
  double sink = 0;
  for (auto& v : x) sink += _mm256_cvtsd_f64(v);
  benchmark::DoNotOptimize(sink);
  return 12.0 * 8 * static_cast<double>(kIters) / s * 1e-9;
}

__attribute__((target("avx512f"))) double avx512_rate() {
  __m512d x[12];
  for (int k = 0; k < 12; ++k) x[k] = _mm512_set1_pd(1.0 + k * 1e-3);
  const __m512d a = _mm512_set1_pd(0.999999), b = _mm512_set1_pd(1e-6);
  double s = 1e30;  // fastest of 5
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = thread_seconds();
    for (long i = 0; i < kIters; ++i)
      for (int k = 0; k < 12; ++k) {
        x[k] = _mm512_fmadd_pd(x[k], a, b);
        __asm__ volatile("" : "+v"(x[k]));
      }
    s = std::min(s, seconds_since(t0));
  }
  double sink = 0;
  for (auto& v : x) sink += _mm512_cvtsd_f64(v);
  benchmark::DoNotOptimize(sink);
  return 12.0 * 16 * static_cast<double>(kIters) / s * 1e-9;
}
#endif

}  // namespace

double Peak::best() const { return std::max({baseline_gflops, fma_gflops, avx512_gflops}); }

Peak measure_peak() {
  Peak p;
#if defined(__x86_64__)
  p.baseline_gflops = baseline_rate();
  if (__builtin_cpu_supports("fma") && __builtin_cpu_supports("avx2")) p.fma_gflops = fma_rate();
  if (__builtin_cpu_supports("avx512f")) p.avx512_gflops = avx512_rate();
#endif
  return p;
}

const Peak& peak() {
  static const Peak p = measure_peak();
  return p;
}

void report_flops(benchmark::State& state, double flops_per_iteration) {
  const double total = flops_per_iteration * static_cast<double>(state.iterations());
  state.counters["flop/it"] = flops_per_iteration;
  state.counters["GFLOP/s"] = benchmark::Counter(total * 1e-9, benchmark::Counter::kIsRate);
  // Achieved rate as a fraction of the build ISA's peak, and of the machine's best (AVX-512).
  state.counters["of_peak_build"] = benchmark::Counter(total * 1e-9 / peak().baseline_gflops, benchmark::Counter::kIsRate);
  state.counters["of_peak_machine"] = benchmark::Counter(total * 1e-9 / peak().best(), benchmark::Counter::kIsRate);
  // What the flop count costs at the build ISA's peak, in ns.
  state.counters["ns_at_peak"] = flops_per_iteration / peak().baseline_gflops;
}

}  // namespace switchyard::bench
