#pragma once
// The one floating-point decision of the supervisor, shared by every query. The exported C
// code (graph/src/guard_export_c.cpp) repeats it operation for operation: change both together.

#include <cfloat>
#include <cmath>
#include <cstdint>

#include <switchyard/supervisor/guard_table.hpp>

namespace switchyard::supervisor::detail {

/// −1: the row proven to hold at (x, r); +1: proven violated; 0: undecided.
/// x has table.state_dim values, r at least row.ref_count. Computes s = Σ a_i x_i + Σ c_j r_j − b
/// left to right and t = Σ |terms| + |b|; with N = state_dim + ref_count + 1 terms,
/// e = (N + 2)·2⁻⁵² · t + 2·ref_error·Σ|r_j| + N·2⁻¹⁰²² bounds |fl(s) − s| (γ_N ≈ N·2⁻⁵³, doubled
/// to cover e's own rounding and fl(t) ≤ t; the last term covers underflow of the products).
/// A non-finite e (overflow, NaN) is undecided.
inline int row_sign(const GuardTable& table, const GuardRow& row, const double* x, const double* r) {
  const double* a = table.coefficients.data() + row.coef;
  const std::uint32_t n = table.state_dim;
  double s = 0.0, t = 0.0, rabs = 0.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double p = a[i] * x[i];
    s += p;
    t += std::fabs(p);
  }
  for (std::uint32_t j = 0; j < row.ref_count; ++j) {
    const double p = a[n + j] * r[j];
    s += p;
    t += std::fabs(p);
    rabs += std::fabs(r[j]);
  }
  s -= row.bound;
  t += std::fabs(row.bound);
  const double terms = static_cast<double>(n + row.ref_count + 1);
  const double e = (terms + 2.0) * 0x1p-52 * t + 2.0 * row.ref_error * rabs + terms * 0x1p-1022;
  if (!(e <= DBL_MAX)) return 0;
  if (row.strict) {
    if (s < -e) return -1;
    if (s >= e) return 1;
  } else {
    if (s <= -e) return -1;
    if (s > e) return 1;
  }
  return 0;
}

}  // namespace switchyard::supervisor::detail
