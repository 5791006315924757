// switchyard_bench [--case=zonotope-loop] [Google Benchmark flags]
// Without --case: prints the measured peak, runs the registered benchmarks, then the named
// case zonotope-loop. With --case=NAME: runs only that named case.

#include "bench_common.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  std::string named;
  std::vector<char*> args;
  bool listing = false;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--benchmark_list_tests", 22) == 0) listing = true;
    if (std::strncmp(argv[i], "--case=", 7) == 0)
      named = argv[i] + 7;
    else
      args.push_back(argv[i]);
  }
  const auto& p = switchyard::bench::peak();
  std::printf("peak (one core, measured now): build ISA (SSE2 mul+add) %.1f GFLOP/s, AVX2 FMA %.1f GFLOP/s, AVX-512 FMA %.1f GFLOP/s\n",
              p.baseline_gflops, p.fma_gflops, p.avx512_gflops);
  if (!named.empty()) {
    if (named == "zonotope-loop") return switchyard::bench::run_zonotope_loop();
    std::fprintf(stderr, "unknown case '%s' (known: zonotope-loop)\n", named.c_str());
    return 2;
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return listing ? 0 : switchyard::bench::run_zonotope_loop();
}
