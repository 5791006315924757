#pragma once
// Shared helpers of the bench program: deterministic inputs and the measured peak rate.

#include <switchyard/sets/zonotope.hpp>

#include <Eigen/Core>

#include <cstdint>

namespace switchyard::bench {

/// splitmix64 as specified in BENCHMARKS.md, so that other languages reproduce the inputs.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    s_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = s_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// A double in [-1, 1).
  double uni() { return static_cast<double>(next() >> 11) * 0x1.0p-53 * 2 - 1; }
  /// rows x cols, filled row by row.
  Eigen::MatrixXd matrix(Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = uni();
    return m;
  }
  Zonotope zonotope(Eigen::Index n, Eigen::Index m) {
    Eigen::VectorXd c = matrix(n, 1);
    return Zonotope(std::move(c), matrix(n, m));
  }

 private:
  std::uint64_t s_;
};

/// Peak double-precision rates of one core, measured at start-up by tight multiply-add loops.
struct Peak {
  double baseline_gflops = 0;  // the ISA this program was built for (x86-64: SSE2 mul + add)
  double fma_gflops = 0;       // AVX2 FMA, if the CPU has it
  double avx512_gflops = 0;    // AVX-512 FMA, if the CPU has it
  double best() const;
};
Peak measure_peak();
const Peak& peak();  // measured once

/// Sets the counters that put a case's flop count next to the peak.
}  // namespace switchyard::bench

namespace benchmark {
class State;
}
namespace switchyard::bench {
void report_flops(benchmark::State& state, double flops_per_iteration);
int run_zonotope_loop();
int run_box_coverage();  // bench_box_coverage.cpp (needs the graph module)
}  // namespace switchyard::bench
