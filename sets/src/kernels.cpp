// Hot inner loops of the sets library: a portable version and an AVX version of each, which
// compute the same operations in the same order (four lanes, columns in four streams), so
// that both give bit-identical results and a machine's choice never changes a verdict. No
// fused multiply-add: it would round differently from the portable version.

#include "kernels.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SWITCHYARD_KERNELS_AVX 1
#endif

namespace switchyard::detail::kernels {

namespace {
constexpr std::uint64_t kExponent = 0x7ff0000000000000ULL;
constexpr std::uint64_t kExponentOne = 0x0010000000000000ULL;
constexpr std::uint64_t kSign = 0x8000000000000000ULL;
}  // namespace

namespace portable {

// --- portable versions --------------------------------------------------------------------------
// Lane r of a 4-lane accumulator takes rows i ≡ r (mod 4) of a column; a column's dot product
// is (l0 + l1) + (l2 + l3). Columns go round-robin into four streams, leftover columns into
// stream 0; the streams are summed as (s0 + s1) + (s2 + s3).

void abs_row_sums(const double* G, Index n, Index m, double* s) {
  for (Index i0 = 0; i0 < n; i0 += 4) {
    const Index rows = std::min<Index>(4, n - i0);
    double a[4][4] = {};
    const double* g = G + i0;
    Index j = 0;
    for (; j + 4 <= m; j += 4)
      for (int c = 0; c < 4; ++c)
        for (Index r = 0; r < rows; ++r) a[c][r] += std::abs(g[(j + c) * n + r]);
    for (; j < m; ++j)
      for (Index r = 0; r < rows; ++r) a[0][r] += std::abs(g[j * n + r]);
    for (Index r = 0; r < rows; ++r) s[i0 + r] = (a[0][r] + a[1][r]) + (a[2][r] + a[3][r]);
  }
}

void abs_row_sums_of(const double* G, Index n, const Index* cols, Index count, double* s) {
  for (Index i0 = 0; i0 < n; i0 += 4) {
    const Index rows = std::min<Index>(4, n - i0);
    double a[4] = {};
    for (Index t = 0; t < count; ++t)
      for (Index r = 0; r < rows; ++r) a[r] += std::abs(G[cols[t] * n + i0 + r]);
    for (Index r = 0; r < rows; ++r) s[i0 + r] = a[r];
  }
}

// Dot product of one column with d, lane by lane as the AVX version does it. `neg` flips d.
namespace {
inline double lane_dot(const double* g, const double* d, Index n, bool neg) {
  double l[4] = {};
  for (Index i = 0; i < n; i += 4)
    for (Index r = 0; r < 4 && i + r < n; ++r) l[r] += g[i + r] * (neg ? -d[i + r] : d[i + r]);
  return (l[0] + l[1]) + (l[2] + l[3]);
}
}  // namespace

double abs_dot_sum_impl(const double* G, Index n, Index m, const double* d, bool upper) {
  double t[4] = {};
  Index j = 0;
  for (; j + 4 <= m; j += 4)
    for (int c = 0; c < 4; ++c) {
      const double* g = G + (j + c) * n;
      const double u = lane_dot(g, d, n, false);
      t[c] += upper ? std::max(u, lane_dot(g, d, n, true)) : std::abs(u);
    }
  double total = (t[0] + t[1]) + (t[2] + t[3]);
  for (; j < m; ++j) {
    const double* g = G + j * n;
    const double u = lane_dot(g, d, n, false);
    total += upper ? std::max(u, lane_dot(g, d, n, true)) : std::abs(u);
  }
  return total;
}

void girard_scores(const double* G, Index n, Index m, double* score) {
  for (Index j = 0; j < m; ++j) {
    const double* g = G + j * n;
    double l[4] = {}, mx = 0;
    for (Index i = 0; i < n; i += 4)
      for (Index r = 0; r < 4 && i + r < n; ++r) {
        const double a = std::abs(g[i + r]);
        l[r] += a;
        mx = std::max(mx, a);
      }
    score[j] = ((l[0] + l[1]) + (l[2] + l[3])) - mx;
  }
}

double abs_dot_sum(const double* G, Index n, Index m, const double* d) { return abs_dot_sum_impl(G, n, m, d, false); }
double abs_dot_sum_upper(const double* G, Index n, Index m, const double* d) {
  return abs_dot_sum_impl(G, n, m, d, true);
}

bool all_finite(const double* x, Index n) {
  std::uint64_t acc = 0;
  for (Index i = 0; i < n; ++i) acc |= (std::bit_cast<std::uint64_t>(x[i]) & kExponent) + kExponentOne;
  return (acc & kSign) == 0;
}

bool small_gemm(const double* M, Index k, Index n, const double* X, Index m, double* out) {
  for (Index j = 0; j < m; ++j) {
    const double* x = X + j * n;
    double* o = out + j * k;
    for (Index i0 = 0; i0 < k; i0 += 4) {
      const Index rows = std::min<Index>(4, k - i0);
      double a[4] = {};
      for (Index q = 0; q < n; ++q)
        for (Index r = 0; r < rows; ++r) a[r] += M[q * k + i0 + r] * x[q];
      for (Index r = 0; r < rows; ++r) o[i0 + r] = a[r];
    }
  }
  return all_finite(out, k * m);
}

}  // namespace portable

namespace {

// --- AVX versions ---------------------------------------------------------------------------
#ifdef SWITCHYARD_KERNELS_AVX
#define SWITCHYARD_AVX __attribute__((target("avx")))
#define SWITCHYARD_AVX_LAMBDA __attribute__((target("avx")))

SWITCHYARD_AVX inline __m256i lane_mask(Index rows) {
  return _mm256_set_epi64x(rows > 3 ? -1 : 0, rows > 2 ? -1 : 0, rows > 1 ? -1 : 0, rows > 0 ? -1 : 0);
}

SWITCHYARD_AVX inline __m256d load(const double* p, Index rows, __m256i mask) {
  return rows >= 4 ? _mm256_loadu_pd(p) : _mm256_maskload_pd(p, mask);
}

// [(a0 + a1)... per vector]: lane c of the result is (x_c[0] + x_c[1]) + (x_c[2] + x_c[3]).
SWITCHYARD_AVX inline __m256d sum4(__m256d x0, __m256d x1, __m256d x2, __m256d x3) {
  const __m256d h01 = _mm256_hadd_pd(x0, x1);  // x0[0]+x0[1], x1[0]+x1[1], x0[2]+x0[3], x1[2]+x1[3]
  const __m256d h23 = _mm256_hadd_pd(x2, x3);
  const __m256d lo = _mm256_permute2f128_pd(h01, h23, 0x20);
  const __m256d hi = _mm256_permute2f128_pd(h01, h23, 0x31);
  return _mm256_add_pd(lo, hi);
}

SWITCHYARD_AVX inline double sum1(__m256d x) {
  alignas(32) double v[4];
  _mm256_store_pd(v, x);
  return (v[0] + v[1]) + (v[2] + v[3]);
}

SWITCHYARD_AVX void abs_row_sums_avx(const double* G, Index n, Index m, double* s) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  for (Index i0 = 0; i0 < n; i0 += 4) {
    const Index rows = std::min<Index>(4, n - i0);
    const __m256i mask = lane_mask(rows);
    __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
    const double* g = G + i0;
    Index j = 0;
    for (; j + 4 <= m; j += 4) {
      a0 = _mm256_add_pd(a0, _mm256_andnot_pd(sign, load(g + j * n, rows, mask)));
      a1 = _mm256_add_pd(a1, _mm256_andnot_pd(sign, load(g + (j + 1) * n, rows, mask)));
      a2 = _mm256_add_pd(a2, _mm256_andnot_pd(sign, load(g + (j + 2) * n, rows, mask)));
      a3 = _mm256_add_pd(a3, _mm256_andnot_pd(sign, load(g + (j + 3) * n, rows, mask)));
    }
    for (; j < m; ++j) a0 = _mm256_add_pd(a0, _mm256_andnot_pd(sign, load(g + j * n, rows, mask)));
    const __m256d sum = _mm256_add_pd(_mm256_add_pd(a0, a1), _mm256_add_pd(a2, a3));
    if (rows == 4)
      _mm256_storeu_pd(s + i0, sum);
    else
      _mm256_maskstore_pd(s + i0, mask, sum);
  }
}

SWITCHYARD_AVX void abs_row_sums_of_avx(const double* G, Index n, const Index* cols, Index count, double* s) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  if (n > 4 && n <= 8) {
    // Both row chunks of a column per pass (each entry still sums over t in order).
    const __m256i last = lane_mask(n - 4);
    __m256d a = _mm256_setzero_pd(), b = a;
    for (Index t = 0; t < count; ++t) {
      const double* g = G + cols[t] * n;
      a = _mm256_add_pd(a, _mm256_andnot_pd(sign, _mm256_loadu_pd(g)));
      b = _mm256_add_pd(b, _mm256_andnot_pd(sign, _mm256_maskload_pd(g + 4, last)));
    }
    _mm256_storeu_pd(s, a);
    _mm256_maskstore_pd(s + 4, last, b);
    return;
  }
  for (Index i0 = 0; i0 < n; i0 += 4) {
    const Index rows = std::min<Index>(4, n - i0);
    const __m256i mask = lane_mask(rows);
    __m256d a = _mm256_setzero_pd();
    for (Index t = 0; t < count; ++t)
      a = _mm256_add_pd(a, _mm256_andnot_pd(sign, load(G + cols[t] * n + i0, rows, mask)));
    if (rows == 4)
      _mm256_storeu_pd(s + i0, a);
    else
      _mm256_maskstore_pd(s + i0, mask, a);
  }
}

// Lanes of d (and of -d) for the row chunk starting at i.
struct DChunk {
  __m256d pos, neg;
};

// u (and, when `upper`, v) = lane sums of g · d (and of g · (−d)) over the row chunks.
SWITCHYARD_AVX inline void column_dot(const double* g, const DChunk* dc, Index chunks, Index n, __m256i mask,
                                      bool upper, __m256d& u, __m256d& v) {
  u = _mm256_setzero_pd();
  v = u;
  for (Index c = 0; c < chunks; ++c) {
    const __m256d x = load(g + 4 * c, std::min<Index>(4, n - 4 * c), mask);
    u = _mm256_add_pd(u, _mm256_mul_pd(x, dc[c].pos));
    if (upper) v = _mm256_add_pd(v, _mm256_mul_pd(x, dc[c].neg));
  }
}

SWITCHYARD_AVX double abs_dot_sum_avx(const double* G, Index n, Index m, const double* d, bool upper) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  const Index tail = n % 4;
  const __m256i mask = lane_mask(tail);
  // d in lanes, once (n is small: a zonotope's dimension); heap-free up to 64 rows.
  constexpr Index kMaxChunks = 16;
  const Index chunks = (n + 3) / 4;
  if (chunks > kMaxChunks) return upper ? portable::abs_dot_sum_upper(G, n, m, d) : portable::abs_dot_sum(G, n, m, d);
  DChunk dc[kMaxChunks];
  for (Index c = 0; c < chunks; ++c) {
    const Index rows = std::min<Index>(4, n - 4 * c);
    dc[c].pos = load(d + 4 * c, rows, mask);
    dc[c].neg = _mm256_xor_pd(dc[c].pos, sign);
  }
  __m256d total = _mm256_setzero_pd();
  Index j = 0;
  for (; j + 4 <= m; j += 4) {
    __m256d u0, u1, u2, u3, v0, v1, v2, v3;
    column_dot(G + j * n, dc, chunks, n, mask, upper, u0, v0);
    column_dot(G + (j + 1) * n, dc, chunks, n, mask, upper, u1, v1);
    column_dot(G + (j + 2) * n, dc, chunks, n, mask, upper, u2, v2);
    column_dot(G + (j + 3) * n, dc, chunks, n, mask, upper, u3, v3);
    const __m256d yu = sum4(u0, u1, u2, u3);
    total = _mm256_add_pd(total, upper ? _mm256_max_pd(yu, sum4(v0, v1, v2, v3)) : _mm256_andnot_pd(sign, yu));
  }
  double result = sum1(total);
  for (; j < m; ++j) {
    __m256d u, v;
    column_dot(G + j * n, dc, chunks, n, mask, upper, u, v);
    const double du = sum1(u);
    result += upper ? std::max(du, sum1(v)) : std::abs(du);
  }
  return result;
}

// Lane c of the result is max(x_c[0], ..., x_c[3]).
SWITCHYARD_AVX inline __m256d max4(__m256d x0, __m256d x1, __m256d x2, __m256d x3) {
  const __m256d t0 = _mm256_max_pd(_mm256_unpacklo_pd(x0, x1), _mm256_unpackhi_pd(x0, x1));
  const __m256d t1 = _mm256_max_pd(_mm256_unpacklo_pd(x2, x3), _mm256_unpackhi_pd(x2, x3));
  return _mm256_max_pd(_mm256_permute2f128_pd(t0, t1, 0x20), _mm256_permute2f128_pd(t0, t1, 0x31));
}

// Lane sums and lane maxima of |g| over the row chunks of one column. Chunks = 1 or 2 (n up to
// 4 or 8, the usual dimensions) unrolls the chunks with a branch-free masked load for the last
// one (`last` masks its rows: all lanes when 4 divides n); Chunks = 0 loops at run time. The
// lane sums are 0 + |g_i| + |g_{i+4}| + ... in every variant (0 + a = a exactly).
template <int Chunks>
SWITCHYARD_AVX inline void column_abs(const double* g, Index n, __m256i mask, __m256i last, __m256d& sum,
                                      __m256d& mx) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  if constexpr (Chunks == 1) {
    sum = _mm256_andnot_pd(sign, _mm256_maskload_pd(g, last));
    mx = sum;
  } else if constexpr (Chunks == 2) {
    const __m256d a0 = _mm256_andnot_pd(sign, _mm256_loadu_pd(g));
    const __m256d a1 = _mm256_andnot_pd(sign, _mm256_maskload_pd(g + 4, last));
    sum = _mm256_add_pd(a0, a1);
    mx = _mm256_max_pd(a0, a1);
  } else {
    sum = _mm256_setzero_pd();
    mx = sum;
    for (Index i = 0; i < n; i += 4) {
      const __m256d a = _mm256_andnot_pd(sign, load(g + i, std::min<Index>(4, n - i), mask));
      sum = _mm256_add_pd(sum, a);
      mx = _mm256_max_pd(mx, a);
    }
  }
}

template <int Chunks>
SWITCHYARD_AVX void girard_scores_chunks(const double* G, Index n, Index m, double* score) {
  const __m256i mask = lane_mask(n % 4);
  const __m256i last = lane_mask(n % 4 == 0 ? 4 : n % 4);
  Index j = 0;
  for (; j + 4 <= m; j += 4) {
    __m256d s0, s1, s2, s3, m0, m1, m2, m3;
    column_abs<Chunks>(G + j * n, n, mask, last, s0, m0);
    column_abs<Chunks>(G + (j + 1) * n, n, mask, last, s1, m1);
    column_abs<Chunks>(G + (j + 2) * n, n, mask, last, s2, m2);
    column_abs<Chunks>(G + (j + 3) * n, n, mask, last, s3, m3);
    _mm256_storeu_pd(score + j, _mm256_sub_pd(sum4(s0, s1, s2, s3), max4(m0, m1, m2, m3)));
  }
  for (; j < m; ++j) {
    __m256d s, mx;
    column_abs<Chunks>(G + j * n, n, mask, last, s, mx);
    alignas(32) double v[4];
    _mm256_store_pd(v, mx);
    score[j] = sum1(s) - std::max(std::max(v[0], v[1]), std::max(v[2], v[3]));
  }
}

SWITCHYARD_AVX void girard_scores_avx(const double* G, Index n, Index m, double* score) {
  if (n <= 4) return girard_scores_chunks<1>(G, n, m, score);
  if (n <= 8) return girard_scores_chunks<2>(G, n, m, score);
  girard_scores_chunks<0>(G, n, m, score);
}

// Four output columns at a time (independent accumulators: the additions of one column are a
// serial chain); each output entry still sums its n products in order q = 0..n-1.
SWITCHYARD_AVX bool small_gemm_avx(const double* M, Index k, Index n, const double* X, Index m, double* out) {
  // fin accumulates out · 0 over the stored lanes (masked-off lanes are 0): ±0 while every
  // output is finite, NaN from the first infinite one on (as in all_finite_avx).
  const __m256d zero = _mm256_setzero_pd();
  __m256d fin = zero;
  if (k > 4 && k <= 8) {
    // Both row chunks at once (5- to 8-D states): each broadcast of X serves all rows.
    const __m256i last = lane_mask(k - 4);
    auto store2 = [&](double* o, __m256d a, __m256d b) SWITCHYARD_AVX_LAMBDA {
      fin = _mm256_add_pd(fin, _mm256_add_pd(_mm256_mul_pd(a, zero), _mm256_mul_pd(b, zero)));
      _mm256_storeu_pd(o, a);
      _mm256_maskstore_pd(o + 4, last, b);
    };
    Index j = 0;
    for (; j + 4 <= m; j += 4) {
      const double* x = X + j * n;
      __m256d a0 = zero, a1 = zero, a2 = zero, a3 = zero, b0 = zero, b1 = zero, b2 = zero, b3 = zero;
      for (Index q = 0; q < n; ++q) {
        const __m256d u = _mm256_loadu_pd(M + q * k), v = _mm256_maskload_pd(M + q * k + 4, last);
        const __m256d x0 = _mm256_broadcast_sd(x + q), x1 = _mm256_broadcast_sd(x + n + q);
        const __m256d x2 = _mm256_broadcast_sd(x + 2 * n + q), x3 = _mm256_broadcast_sd(x + 3 * n + q);
        a0 = _mm256_add_pd(a0, _mm256_mul_pd(u, x0));
        b0 = _mm256_add_pd(b0, _mm256_mul_pd(v, x0));
        a1 = _mm256_add_pd(a1, _mm256_mul_pd(u, x1));
        b1 = _mm256_add_pd(b1, _mm256_mul_pd(v, x1));
        a2 = _mm256_add_pd(a2, _mm256_mul_pd(u, x2));
        b2 = _mm256_add_pd(b2, _mm256_mul_pd(v, x2));
        a3 = _mm256_add_pd(a3, _mm256_mul_pd(u, x3));
        b3 = _mm256_add_pd(b3, _mm256_mul_pd(v, x3));
      }
      store2(out + j * k, a0, b0);
      store2(out + (j + 1) * k, a1, b1);
      store2(out + (j + 2) * k, a2, b2);
      store2(out + (j + 3) * k, a3, b3);
    }
    for (; j < m; ++j) {
      const double* x = X + j * n;
      __m256d a = zero, b = zero;
      for (Index q = 0; q < n; ++q) {
        const __m256d xq = _mm256_broadcast_sd(x + q);
        a = _mm256_add_pd(a, _mm256_mul_pd(_mm256_loadu_pd(M + q * k), xq));
        b = _mm256_add_pd(b, _mm256_mul_pd(_mm256_maskload_pd(M + q * k + 4, last), xq));
      }
      store2(out + j * k, a, b);
    }
    return _mm256_movemask_pd(_mm256_cmp_pd(fin, zero, _CMP_EQ_OQ)) == 0xF;
  }
  for (Index i0 = 0; i0 < k; i0 += 4) {
    const Index rows = std::min<Index>(4, k - i0);
    const __m256i mask = lane_mask(rows);
    auto store = [&](double* o, __m256d a) SWITCHYARD_AVX_LAMBDA {
      fin = _mm256_add_pd(fin, _mm256_mul_pd(a, zero));
      if (rows == 4)
        _mm256_storeu_pd(o, a);
      else
        _mm256_maskstore_pd(o, mask, a);
    };
    Index j = 0;
    for (; j + 4 <= m; j += 4) {
      const double* x = X + j * n;
      __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
      for (Index q = 0; q < n; ++q) {
        const __m256d mq = load(M + q * k + i0, rows, mask);
        a0 = _mm256_add_pd(a0, _mm256_mul_pd(mq, _mm256_broadcast_sd(x + q)));
        a1 = _mm256_add_pd(a1, _mm256_mul_pd(mq, _mm256_broadcast_sd(x + n + q)));
        a2 = _mm256_add_pd(a2, _mm256_mul_pd(mq, _mm256_broadcast_sd(x + 2 * n + q)));
        a3 = _mm256_add_pd(a3, _mm256_mul_pd(mq, _mm256_broadcast_sd(x + 3 * n + q)));
      }
      store(out + j * k + i0, a0);
      store(out + (j + 1) * k + i0, a1);
      store(out + (j + 2) * k + i0, a2);
      store(out + (j + 3) * k + i0, a3);
    }
    for (; j < m; ++j) {
      const double* x = X + j * n;
      __m256d a = _mm256_setzero_pd();
      for (Index q = 0; q < n; ++q)
        a = _mm256_add_pd(a, _mm256_mul_pd(load(M + q * k + i0, rows, mask), _mm256_broadcast_sd(x + q)));
      store(out + j * k + i0, a);
    }
  }
  return _mm256_movemask_pd(_mm256_cmp_pd(fin, zero, _CMP_EQ_OQ)) == 0xF;
}

// x · 0 is ±0 for finite x and NaN for ±∞ and NaN, so the sum of the x · 0 is zero exactly
// when every entry is finite (in any rounding mode: ±0 + ±0 is ±0, NaN propagates).
SWITCHYARD_AVX bool all_finite_avx(const double* x, Index n) {
  const __m256d zero = _mm256_setzero_pd();
  __m256d a0 = zero, a1 = zero;
  Index i = 0;
  for (; i + 8 <= n; i += 8) {
    a0 = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_loadu_pd(x + i), zero));
    a1 = _mm256_add_pd(a1, _mm256_mul_pd(_mm256_loadu_pd(x + i + 4), zero));
  }
  for (; i < n; i += 4) {
    const Index rows = std::min<Index>(4, n - i);
    a0 = _mm256_add_pd(a0, _mm256_mul_pd(load(x + i, rows, lane_mask(rows)), zero));
  }
  // Ordered comparison: false for NaN lanes.
  const __m256d ok = _mm256_cmp_pd(_mm256_add_pd(a0, a1), zero, _CMP_EQ_OQ);
  return _mm256_movemask_pd(ok) == 0xF;
}

bool detect_avx() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx") != 0;
}
#else
bool detect_avx() { return false; }
#endif

const bool kAvx = detect_avx();

}  // namespace

bool using_avx() { return kAvx; }

bool all_finite(const double* x, Index n) {
#ifdef SWITCHYARD_KERNELS_AVX
  // Short vectors (centers, boxes) are done before the AVX version has set up its lanes.
  if (kAvx && n >= 16) return all_finite_avx(x, n);
#endif
  return portable::all_finite(x, n);
}

void abs_row_sums(const double* G, Index n, Index m, double* s) {
#ifdef SWITCHYARD_KERNELS_AVX
  if (kAvx) return abs_row_sums_avx(G, n, m, s);
#endif
  portable::abs_row_sums(G, n, m, s);
}

void abs_row_sums_of(const double* G, Index n, const Index* cols, Index count, double* s) {
#ifdef SWITCHYARD_KERNELS_AVX
  if (kAvx) return abs_row_sums_of_avx(G, n, cols, count, s);
#endif
  portable::abs_row_sums_of(G, n, cols, count, s);
}

double abs_dot_sum(const double* G, Index n, Index m, const double* d) {
#ifdef SWITCHYARD_KERNELS_AVX
  if (kAvx) return abs_dot_sum_avx(G, n, m, d, false);
#endif
  return portable::abs_dot_sum(G, n, m, d);
}

double abs_dot_sum_upper(const double* G, Index n, Index m, const double* d) {
#ifdef SWITCHYARD_KERNELS_AVX
  if (kAvx) return abs_dot_sum_avx(G, n, m, d, true);
#endif
  return portable::abs_dot_sum_upper(G, n, m, d);
}

void girard_scores(const double* G, Index n, Index m, double* score) {
#ifdef SWITCHYARD_KERNELS_AVX
  if (kAvx) return girard_scores_avx(G, n, m, score);
#endif
  portable::girard_scores(G, n, m, score);
}

bool small_gemm(const double* M, Index k, Index n, const double* X, Index m, double* out) {
#ifdef SWITCHYARD_KERNELS_AVX
  if (kAvx) return small_gemm_avx(M, k, n, X, m, out);
#endif
  return portable::small_gemm(M, k, n, X, m, out);
}

}  // namespace switchyard::detail::kernels
