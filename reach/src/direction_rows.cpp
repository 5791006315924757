// The tube's sets in one direction at every sample, as bounds affine in r_i (DirectionRows):
// what the rows of every target read. docs/reach.md, "From containment to linear inequalities".
#include "direction_rows.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <switchyard/sets.hpp>

#include "internal.hpp"
#include "set_stream.hpp"

namespace switchyard::reach::detail {
namespace {

// A row direction a with one non-zero entry λ at m (boxes give λ = ±1).
struct AxisRow {
  bool axis = false;
  Eigen::Index m = 0;
  double lambda = 0.0;
};
AxisRow axis_row(const Eigen::VectorXd& a) {
  AxisRow w;
  for (Eigen::Index q = 0; q < a.size(); ++q) {
    if (a(q) == 0.0) continue;
    if (w.axis || !std::isfinite(a(q))) return AxisRow{};
    w = {true, q, a(q)};
  }
  return w;
}
// Upper bound of sup over the set of λ x_m from the axis supports hi = sup x_m, lo = sup(−x_m)
// (both upper bounds). For λ = ±1 it is exactly support_upper(Z, ±e_m).
double axis_support(const Eigen::MatrixXd& hi, const Eigen::MatrixXd& lo, std::size_t s, const AxisRow& w) {
  const auto c = static_cast<Eigen::Index>(s);
  if (w.lambda == 1.0) return hi(w.m, c);
  if (w.lambda == -1.0) return lo(w.m, c);
  RoundUpward up;
  return w.lambda > 0 ? w.lambda * hi(w.m, c) : (-w.lambda) * lo(w.m, c);
}

// α = M.midᵀ a (round to nearest), d = |M.rad|ᵀ|a| + γ |M.mid|ᵀ|a| (upward: it covers α's
// rounding), for a general direction a.
// In two parts, for loops that hold one guard: lin_alpha in round to nearest, then
// lin_allowance_unguarded with upward rounding set by the caller.
void lin_alpha(const MatrixEnclosure& M, const Eigen::VectorXd& a, double* alpha) {
  const Eigen::Index mi = M.mid.cols();
  for (Eigen::Index j = 0; j < mi; ++j) alpha[j] = M.mid.col(j).dot(a);
}
void lin_allowance_unguarded(const MatrixEnclosure& M, const Eigen::VectorXd& a, double* d) {
  const Eigen::Index mi = M.mid.cols();
  const double g = gamma_n(a.size() + 1);
  for (Eigen::Index j = 0; j < mi; ++j) {
    double t1 = 0.0, t2 = 0.0;
    for (Eigen::Index i = 0; i < M.mid.rows(); ++i) {
      t1 += std::abs(M.rad(i, j)) * std::abs(a(i));
      t2 += std::abs(M.mid(i, j)) * std::abs(a(i));
    }
    d[j] = t1 + t2 * g;
  }
}

// One sample of a direction's rows (see DirectionRows): [α | d | κ] from the map M of r_i − r0
// and an upper bound `sup` of a·x over the set at r = r0: a·x ≤ sup + α·(r_i − r0) + d·|r_i − r0|,
// and κ = upper(sup − α·r0) moves the origin into the constant.
// The caller has set upward rounding (loops over samples hold one guard, not one per sample).
void finish_sample_unguarded(double* out, Eigen::Index mi, double sup, const Eigen::VectorXd& r0) {
  double k = sup;
  for (Eigen::Index l = 0; l < r0.size(); ++l) k += (-out[l]) * r0(l);
  out[2 * mi] = k;
}

// The direction rows of a in the tube's shared samples (ax): the axis supports and maps for
// axis directions (λ e_m), the supports of the sets and the maps otherwise.
std::shared_ptr<DirectionRows> direction_rows_from(const ModeTube& tube, const AxisSamples& ax, bool segments,
                                                   const Eigen::VectorXd& a, Eigen::Index mi) {
  auto D = std::make_shared<DirectionRows>();
  D->mi = mi;
  const std::vector<MatrixEnclosure>& maps = segments ? ax.seg_map : ax.point_map;
  const std::size_t count = maps.size();
  D->coef.resize(count * static_cast<std::size_t>(D->stride()));
  const AxisRow w = axis_row(a);
  const double g = gamma_n(tube.k + 1);
  const Eigen::Index stride = D->stride();
  if (w.axis) {
    // α = λ·mid(m, ·) is exact for λ = ±1 and otherwise within the γ allowance in d, as for
    // lin_alpha and lin_allowance_unguarded (the same numbers: a test compares both).
    RoundUpward up;
    const double al = std::abs(w.lambda);
    for (std::size_t s = 0; s < count; ++s) {
      double* c = D->coef.data() + static_cast<Eigen::Index>(s) * stride;
      const MatrixEnclosure& M = maps[s];
      for (Eigen::Index l = 0; l < mi; ++l) {
        c[l] = M.mid(w.m, l) * w.lambda;
        c[mi + l] = std::abs(M.rad(w.m, l)) * al + (std::abs(M.mid(w.m, l)) * al) * g;
      }
      const double sup = segments ? axis_support(ax.seg_hi, ax.seg_lo, s, w) : axis_support(ax.point_hi, ax.point_lo, s, w);
      finish_sample_unguarded(c, mi, sup, tube.reference_origin);
    }
  } else {
    // α of every sample first (round to nearest), then the upward parts in one guard
    for (std::size_t s = 0; s < count; ++s)
      lin_alpha(maps[s], a, D->coef.data() + static_cast<Eigen::Index>(s) * stride);
    RoundUpward up;
    for (std::size_t s = 0; s < count; ++s) {
      double* c = D->coef.data() + static_cast<Eigen::Index>(s) * stride;
      lin_allowance_unguarded(maps[s], a, c + mi);
      finish_sample_unguarded(c, mi, support_upper_unguarded(segments ? ax.seg_sets[s] : ax.point_sets[s], a),
                              tube.reference_origin);
    }
  }
  if (!segments) D->summarize();  // (only the entry rows, of point sets, are scanned by blocks)
  return D;
}

// The direction rows of a, from the tube's cache (computed on first use; thread-safe: two
// threads may both compute them, the values are the same).
std::shared_ptr<const DirectionRows> cached_direction_rows(const ModeTube& tube, const AxisSamples& ax, bool segments,
                                                           const Eigen::VectorXd& a, Eigen::Index mi) {
  return tube.cache->find_or_make(tube.cache->directions,
                                  std::make_pair(segments, std::vector<double>(a.data(), a.data() + a.size())),
                                  [&]() -> std::shared_ptr<const DirectionRows> {
                                    return direction_rows_from(tube, ax, segments, a, mi);
                                  });
}

// The direction rows of several directions in one pass over the samples, from the sets
// rebuilt per sample (not stored). α and d come from `base`'s cached rows when given (a tube
// that differs from this one only in its initial set, whose maps are the same: a split table's
// tube, which serves one table only), else from the maps rebuilt per sample (the general path
// that a test compares with the shared one).
std::vector<std::shared_ptr<const DirectionRows>> streamed_direction_rows(const ModeTube& tube, const ModeTube* base,
                                                                          bool segments,
                                                                          const std::vector<Eigen::VectorXd>& dirs,
                                                                          Eigen::Index mi) {
  const std::size_t K = tube.size();
  const std::size_t count = segments ? (K == 0 ? 0 : K - 1) : K;
  std::vector<std::shared_ptr<DirectionRows>> out;
  for (std::size_t q = 0; q < dirs.size(); ++q) {
    if (base) {
      out.push_back(std::make_shared<DirectionRows>(*cached_direction_rows(*base, axis_samples(*base), segments, dirs[q], mi)));
    } else {
      out.push_back(std::make_shared<DirectionRows>());
      out.back()->mi = mi;
      out.back()->coef.resize(count * static_cast<std::size_t>(2 * mi + 1));
    }
  }
  std::optional<MatrixEnclosure> Mloc;
  SetStream sets(tube, segments);
  for (std::size_t s = 0; s < count && !dirs.empty(); ++s) {
    const Zonotope& Z = sets.at(s);  // (round to nearest, as point_set)
    if (!base) {
      Mloc = segments ? tube.segment_map(s) : tube.point_map(s);
      for (std::size_t q = 0; q < dirs.size(); ++q)
        lin_alpha(*Mloc, dirs[q], out[q]->coef.data() + static_cast<Eigen::Index>(s) * (2 * mi + 1));
    }
    RoundUpward up;  // one guard per sample for all directions
    for (std::size_t q = 0; q < dirs.size(); ++q) {
      double* c = out[q]->coef.data() + static_cast<Eigen::Index>(s) * (2 * mi + 1);
      if (!base) lin_allowance_unguarded(*Mloc, dirs[q], c + mi);
      finish_sample_unguarded(c, mi, support_upper_unguarded(Z, dirs[q]), tube.reference_origin);
    }
  }
  if (!segments)
    for (auto& D : out) D->summarize();
  return {out.begin(), out.end()};
}


}  // namespace

std::vector<std::shared_ptr<const DirectionRows>> DirectionSource::operator()(bool segments,
                                                                              const std::vector<Eigen::VectorXd>& dirs) const {
  if (!shared && !base) return streamed_direction_rows(tube, nullptr, segments, dirs, mi);
  if (!shared) return cached_streamed(segments, dirs);
  std::vector<std::shared_ptr<const DirectionRows>> out;
  for (const auto& a : dirs) out.push_back(cached_direction_rows(tube, *shared, segments, a, mi));
  return out;
}

// A split table's tube serves every table whose rest part is the same (pair_table caches it):
// its streamed rows are kept in its cache, and the directions it lacks are streamed in one pass.
std::vector<std::shared_ptr<const DirectionRows>> DirectionSource::cached_streamed(
    bool segments, const std::vector<Eigen::VectorXd>& dirs) const {
  std::vector<std::shared_ptr<const DirectionRows>> out(dirs.size());
  std::vector<Eigen::VectorXd> missing;
  std::vector<std::size_t> where;
  auto key = [&](const Eigen::VectorXd& a) { return std::make_pair(segments, std::vector<double>(a.data(), a.data() + a.size())); };
  for (std::size_t q = 0; q < dirs.size(); ++q) {
    if (auto known = tube.cache->find(tube.cache->directions, key(dirs[q]))) {
      out[q] = std::move(*known);
    } else {
      missing.push_back(dirs[q]);
      where.push_back(q);
    }
  }
  if (missing.empty()) return out;
  const auto made = streamed_direction_rows(tube, base, segments, missing, mi);
  for (std::size_t u = 0; u < made.size(); ++u) out[where[u]] = tube.cache->put(tube.cache->directions, key(missing[u]), made[u]);
  return out;
}

void DirectionRows::summarize() {
  const auto st = static_cast<std::size_t>(stride()), m = static_cast<std::size_t>(mi);
  const std::size_t n = coef.size() / st, w = 3 * m + 1;
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  blocks.resize(nb * w);
  for (std::size_t k = 0; k < nb; ++k) {
    double* b = blocks.data() + k * w;
    const double* c = coef.data() + k * kBlock * st;
    for (std::size_t l = 0; l < m; ++l) {
      b[l] = b[m + l] = c[l];
      b[2 * m + l] = c[m + l];
    }
    b[3 * m] = c[2 * m];
    const std::size_t end = std::min(n, (k + 1) * kBlock);
    for (std::size_t s = k * kBlock + 1; s < end; ++s) {
      c = coef.data() + s * st;
      for (std::size_t l = 0; l < m; ++l) {
        b[l] = std::min(b[l], c[l]);
        b[m + l] = std::max(b[m + l], c[l]);
        b[2 * m + l] = std::min(b[2 * m + l], c[m + l]);
      }
      b[3 * m] = std::min(b[3 * m], c[2 * m]);
    }
  }
}

const AxisSamples& axis_samples(const ModeTube& tube) {
  if (!tube.cache) throw std::invalid_argument("consistency: the tube was not computed by mode_tube");
  TubeCache& c = *tube.cache;
  std::call_once(c.axis_once, [&] {
    auto ax = std::make_unique<AxisSamples>();
    const std::size_t K = tube.size();
    const Eigen::Index k = tube.k;
    const auto Kc = static_cast<Eigen::Index>(K);
    ax->point_hi.resize(k, Kc);
    ax->point_lo.resize(k, Kc);
    ax->seg_hi.resize(k, std::max<Eigen::Index>(Kc - 1, 0));
    ax->seg_lo.resize(k, std::max<Eigen::Index>(Kc - 1, 0));
    ax->point_map.reserve(K);
    ax->seg_map.reserve(K);
    auto fill = [&](const Zonotope& Z, Eigen::MatrixXd& hi, Eigen::MatrixXd& lo, Eigen::Index col) {
      axis_supports_upper(Z, hi.col(col).data(), lo.col(col).data());  // support_upper(Z, ±e_m)
    };
    ax->point_sets.reserve(K);
    ax->seg_sets.reserve(K);
    for (std::size_t s = 0; s < K; ++s) {
      const auto col = static_cast<Eigen::Index>(s);
      ax->point_sets.push_back(tube.point_set(s));
      fill(ax->point_sets.back(), ax->point_hi, ax->point_lo, col);
      ax->point_map.push_back(tube.point_map(s));
      if (s + 1 < K) {
        ax->seg_sets.push_back(tube.segment_set(s));
        fill(ax->seg_sets.back(), ax->seg_hi, ax->seg_lo, col);
        ax->seg_map.push_back(tube.segment_map(s));
      }
    }
    c.axis = std::move(ax);
  });
  return *c.axis;
}

}  // namespace switchyard::reach::detail
