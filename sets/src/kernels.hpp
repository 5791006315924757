#pragma once
// Hot inner loops of the sets library on raw column-major arrays (private header).
//
// Each kernel has a portable version and, on x86-64, an AVX version chosen once at run
// time (the build itself stays at the baseline x86-64 ISA, so binaries run on any x86-64 and
// the installed headers impose nothing on users). The kernels compute in the caller's rounding
// mode: under a RoundUpward guard every addition and multiplication rounds up, so sums of
// nonnegative terms are upper bounds whatever their order (the callers rely on this and state
// it). Both versions compute in the same order and give bit-identical results.

#include <cstddef>
#include <cstdint>

namespace switchyard::detail::kernels {

using Index = std::ptrdiff_t;

/// True when no entry of x[0..n) is NaN or infinite. Exact in any rounding mode: the portable
/// version tests the exponent bits, the AVX one sums x · 0 (±0 for finite x, NaN otherwise).
bool all_finite(const double* x, Index n);

/// s[i] = Σ_j |G(i, j)| for the n × m column-major G, in the current rounding mode.
void abs_row_sums(const double* G, Index n, Index m, double* s);

/// s[i] = Σ_t |G(i, cols[t])| over the `count` columns listed, in the current rounding mode.
void abs_row_sums_of(const double* G, Index n, const Index* cols, Index count, double* s);

/// Σ_j |G(:, j) · d| for the n × m column-major G: the generator part of a zonotope's support
/// function, approximate (round to nearest).
double abs_dot_sum(const double* G, Index n, Index m, const double* d);

/// Upper bound of Σ_j |G(:, j) · d|: only valid inside a RoundUpward guard (each column's dot
/// product is bounded from above in both signs, and the larger bound is added).
double abs_dot_sum_upper(const double* G, Index n, Index m, const double* d);

/// score[j] = ||G(:, j)||_1 − ||G(:, j)||_∞ (Girard's reduction score), round to nearest.
void girard_scores(const double* G, Index n, Index m, double* score);

/// out = M X for the k × n column-major M and the n × m column-major X (out is k × m and does
/// not alias M or X), round to nearest. Returns whether every entry of out is finite (the
/// check of all_finite, done on the results while they are in registers).
bool small_gemm(const double* M, Index k, Index n, const double* X, Index m, double* out);

/// The portable versions, always available (the tests check that the dispatched versions give
/// bit-identical results).
namespace portable {
bool all_finite(const double* x, Index n);
void abs_row_sums(const double* G, Index n, Index m, double* s);
void abs_row_sums_of(const double* G, Index n, const Index* cols, Index count, double* s);
double abs_dot_sum(const double* G, Index n, Index m, const double* d);
double abs_dot_sum_upper(const double* G, Index n, Index m, const double* d);
void girard_scores(const double* G, Index n, Index m, double* score);
bool small_gemm(const double* M, Index k, Index n, const double* X, Index m, double* out);
}  // namespace portable

/// Whether the AVX versions are in use on this machine (reported by the bench program).
bool using_avx();

}  // namespace switchyard::detail::kernels
