// switchyard_bench [--case=zonotope-loop|box-coverage] [--malloc-default] [Google Benchmark flags]
// Without --case: prints the measured peak, runs the registered benchmarks, then the named
// case zonotope-loop. With --case=NAME: runs only that named case.
//
// Memory: a case that builds and frees megabytes per iteration (a reach tube stores ~4 KB per
// step) makes glibc trim the freed heap back to the system after each iteration and fault it
// in again in the next; on this VM a page fault costs microseconds and the 8-D tube case then
// measured ~13 ms instead of ~2 ms. Unless --malloc-default is given, the program keeps freed
// memory (M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = 32 MiB), so the cases time the computation, and
// says so.

#include "bench_common.hpp"

#include <benchmark/benchmark.h>

#include <malloc.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  std::string named;
  std::vector<char*> args;
  bool listing = false, malloc_default = false;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--benchmark_list_tests", 22) == 0) listing = true;
    if (std::strncmp(argv[i], "--case=", 7) == 0)
      named = argv[i] + 7;
    else if (std::strcmp(argv[i], "--malloc-default") == 0)
      malloc_default = true;
    else
      args.push_back(argv[i]);
  }
  if (!malloc_default) {
    constexpr int kKeep = 32 << 20;
    mallopt(M_TRIM_THRESHOLD, kKeep);
    mallopt(M_MMAP_THRESHOLD, kKeep);
    std::printf("malloc: freed memory kept in the process (trim and mmap thresholds 32 MiB; --malloc-default for glibc's)\n");
  }
  const auto& p = switchyard::bench::peak();
  std::printf("peak (one core, measured now): build ISA (SSE2 mul+add) %.1f GFLOP/s, AVX2 FMA %.1f GFLOP/s, AVX-512 FMA %.1f GFLOP/s\n",
              p.baseline_gflops, p.fma_gflops, p.avx512_gflops);
  if (!named.empty()) {
    if (named == "zonotope-loop") return switchyard::bench::run_zonotope_loop();
    if (named == "box-coverage") return switchyard::bench::run_box_coverage();
    std::fprintf(stderr, "unknown case '%s' (known: zonotope-loop, box-coverage)\n", named.c_str());
    return 2;
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return listing ? 0 : switchyard::bench::run_zonotope_loop();
}
