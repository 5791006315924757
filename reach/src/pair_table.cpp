#include "pair_table.hpp"
#include "consistency_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include <switchyard/sets.hpp>

#include "fast_paths.hpp"
#include "internal.hpp"
#include "row_order.hpp"
#include "set_stream.hpp"

namespace switchyard::reach::detail {
namespace {

// A content fingerprint of a mode (the cache key): everything the table depends on.
void mix(std::uint64_t& h, std::uint64_t v) {
  h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
}
void mix_d(std::uint64_t& h, double d) {
  std::uint64_t v;
  static_assert(sizeof(v) == sizeof(d));
  std::memcpy(&v, &d, sizeof(v));
  mix(h, v);
}
// (a Ref: vectors are read in place, not copied into a temporary matrix; fingerprints are taken
// per pair of a graph build)
void mix_m(std::uint64_t& h, const Eigen::Ref<const Eigen::MatrixXd>& M) {
  mix(h, static_cast<std::uint64_t>(M.rows()));
  mix(h, static_cast<std::uint64_t>(M.cols()));
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i) mix_d(h, M(i, j));
}
void mix_set(std::uint64_t& h, const ProductSet& s) {
  mix(h, static_cast<std::uint64_t>(s.dim()));
  for (const auto& e : s.blocks()) {
    for (auto c : e.coords) mix(h, static_cast<std::uint64_t>(c));
    mix(h, e.set.index());
    std::visit(
        [&](const auto& b) {
          using T = std::decay_t<decltype(b)>;
          if constexpr (std::is_same_v<T, Box>) {
            mix_m(h, b.lower());
            mix_m(h, b.upper());
            mix(h, static_cast<std::uint64_t>(b.boundary()));
          } else if constexpr (std::is_same_v<T, Ball>) {
            mix_m(h, b.center());
            mix_d(h, b.radius());
            mix(h, static_cast<std::uint64_t>(b.boundary()));
          } else if constexpr (std::is_same_v<T, Zonotope>) {
            mix_m(h, b.center());
            mix_m(h, b.generators());
          } else {
            mix_m(h, b.A());
            mix_m(h, b.b());
            mix(h, static_cast<std::uint64_t>(b.boundary()));
          }
        },
        e.set);
  }
}
}  // namespace

std::string fingerprint(const SetpointMode& m) {
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : m.name) mix(h, static_cast<std::uint64_t>(static_cast<unsigned char>(c)));
  for (auto c : m.tracked) mix(h, static_cast<std::uint64_t>(c));
  mix_m(h, m.equilibrium_offset);
  mix_m(h, m.equilibrium_map);
  mix_m(h, m.initial_shift);
  mix_set(h, m.initial_base);
  mix_set(h, m.constraints);
  return fmt::format("{}#{:016x}", m.name, h);
}

namespace {

// Upper bound of |v|ᵀ|M| (as a vector over M's columns).
Eigen::VectorXd abs_t_mul(const Eigen::MatrixXd& M, const Eigen::VectorXd& v) {
  RoundUpward up;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(M.cols());
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i) r(j) += std::abs(M(i, j)) * std::abs(v(i));
  return r;
}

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

// Rows written straight into the LinearRows they become (no copy at the end). reserve() with
// the final count avoids regrowing the coefficient matrix, which for a table of K samples is
// hundreds of kilobytes (a large allocation: fresh pages on every regrowth).
struct RowBuilder {
  LinearRows L;
  Eigen::Index n = 0;
  RowBuilder(Eigen::Index mi, Eigen::Index mj) {
    L.mi = mi;
    L.mj = mj;
  }
  void reserve(Eigen::Index rows) {
    const Eigen::Index w = 2 * L.mi + 2 * L.mj;
    if (rows <= L.coef.rows()) return;
    L.coef.conservativeResize(rows, w);
    L.rhs.conservativeResize(rows);
    L.strict.reserve(static_cast<std::size_t>(rows));
  }
  // upper(α r_i + d_i |r_i| + β r_j + d_j |r_j|) <= rhs
  void add(const Eigen::VectorXd& alpha, const Eigen::VectorXd& di, const Eigen::VectorXd& beta,
           const Eigen::VectorXd& dj, double r, bool s) {
    if (n == L.coef.rows()) reserve(std::max<Eigen::Index>(8, 2 * n));
    const Eigen::Index mi = L.mi, mj = L.mj;
    double* c = L.coef.data() + n * L.coef.cols();
    for (Eigen::Index l = 0; l < mi; ++l) c[l] = alpha(l);
    for (Eigen::Index l = 0; l < mi; ++l) c[mi + l] = di(l);
    for (Eigen::Index l = 0; l < mj; ++l) c[2 * mi + l] = beta.size() ? beta(l) : 0.0;
    for (Eigen::Index l = 0; l < mj; ++l) c[2 * mi + mj + l] = dj.size() ? dj(l) : 0.0;
    L.rhs(n) = r;
    L.strict.push_back(s ? 1 : 0);
    ++n;
  }
  LinearRows finish(const Eigen::VectorXd& origin = Eigen::VectorXd()) {
    L.ri_origin = origin.size() ? origin : Eigen::VectorXd::Zero(L.mi);
    if (n != L.coef.rows()) {
      L.coef.conservativeResize(n, 2 * L.mi + 2 * L.mj);
      L.rhs.conservativeResize(n);
    }
    return std::move(L);
  }
};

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
  auto key = std::make_pair(segments, std::vector<double>(a.data(), a.data() + a.size()));
  {
    std::lock_guard<std::mutex> lock(tube.cache->mutex);
    auto it = tube.cache->directions.find(key);
    if (it != tube.cache->directions.end()) return it->second;
  }
  std::shared_ptr<const DirectionRows> D = direction_rows_from(tube, ax, segments, a, mi);
  std::lock_guard<std::mutex> lock(tube.cache->mutex);
  return tube.cache->directions.emplace(std::move(key), std::move(D)).first->second;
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

// Where a table's direction rows come from: the tube's shared samples and its cache (shared),
// or one pass over the samples per kind (streamed; `base` as for streamed_direction_rows).
struct DirectionSource {
  const ModeTube& tube;
  const AxisSamples* shared = nullptr;
  const ModeTube* base = nullptr;
  Eigen::Index mi = 0;
  std::vector<std::shared_ptr<const DirectionRows>> operator()(bool segments, const std::vector<Eigen::VectorXd>& dirs) const {
    if (!shared && !base) return streamed_direction_rows(tube, nullptr, segments, dirs, mi);
    if (!shared) return cached_streamed(segments, dirs);
    std::vector<std::shared_ptr<const DirectionRows>> out;
    for (const auto& a : dirs) out.push_back(cached_direction_rows(tube, *shared, segments, a, mi));
    return out;
  }
  // A split table's tube serves every table whose rest part is the same (pair_table caches it):
  // its streamed rows are kept in its cache, and the directions it lacks are streamed in one pass.
  std::vector<std::shared_ptr<const DirectionRows>> cached_streamed(bool segments, const std::vector<Eigen::VectorXd>& dirs) const {
    std::vector<std::shared_ptr<const DirectionRows>> out(dirs.size());
    std::vector<Eigen::VectorXd> missing;
    std::vector<std::size_t> where;
    {
      std::lock_guard<std::mutex> lock(tube.cache->mutex);
      for (std::size_t q = 0; q < dirs.size(); ++q) {
        auto it = tube.cache->directions.find({segments, std::vector<double>(dirs[q].data(), dirs[q].data() + dirs[q].size())});
        if (it != tube.cache->directions.end()) {
          out[q] = it->second;
        } else {
          missing.push_back(dirs[q]);
          where.push_back(q);
        }
      }
    }
    if (missing.empty()) return out;
    const auto made = streamed_direction_rows(tube, base, segments, missing, mi);
    std::lock_guard<std::mutex> lock(tube.cache->mutex);
    for (std::size_t u = 0; u < made.size(); ++u) {
      const Eigen::VectorXd& a = missing[u];
      out[where[u]] =
          tube.cache->directions.emplace(std::make_pair(segments, std::vector<double>(a.data(), a.data() + a.size())), made[u])
              .first->second;
    }
    return out;
  }
};

// lower(b − |b|·margin): the bound a row is tested against (the margin covers the rounding of
// the set descriptions).
double row_bound(double b) {
  RoundUpward up;
  return -((-b) + std::abs(b) * kUnitMargin());
}

// The target side of `rows` (a·x + ar·r_j <= b each; negate: the rows (−a)·x + (−ar)·r_j < −b,
// the "disjoint" side of outer rows), and in `dirs` the directions whose rows they read.
SampledRows target_side(const std::vector<Row>& rows, bool negate, Eigen::Index mi, Eigen::Index mj,
                        const Eigen::VectorXd& origin, std::vector<Eigen::VectorXd>& dirs) {
  SampledRows R;
  R.mi = mi;
  R.mj = mj;
  R.ri_origin = origin.size() ? origin : Eigen::VectorXd::Zero(mi);
  const auto n = static_cast<Eigen::Index>(rows.size());
  R.target.setZero(n, 2 * mj);
  R.b.resize(n);
  for (Eigen::Index q = 0; q < n; ++q) {
    const Row& r = rows[static_cast<std::size_t>(q)];
    dirs.push_back(negate ? (-r.a).eval() : r.a);
    if (mj > 0 && r.ar.size()) {
      RoundUpward up;
      for (Eigen::Index l = 0; l < mj; ++l) {
        R.target(q, l) = negate ? -r.ar(l) : r.ar(l);
        R.target(q, mj + l) = std::abs(r.ar(l)) * gamma_n(8);
      }
    }
    R.b(q) = row_bound(negate ? -r.b : r.b);
    R.strict.push_back(negate || r.strict ? 1 : 0);
  }
  return R;
}

// The X_i rows as LinearRows (zero r_j columns): α·r_i + d·|r_i − r0| <= lower(b' − κ) per
// segment, from the same direction rows.
LinearRows x_rows_of(const SampledRows& X, std::size_t segments) {
  LinearRows L;
  L.mi = X.mi;
  L.mj = X.mj;
  L.ri_origin = X.ri_origin;
  const Eigen::Index n = X.rows(), mi = X.mi;
  L.coef.setZero(static_cast<Eigen::Index>(segments) * n, 2 * X.mi + 2 * X.mj);
  L.rhs.resize(L.coef.rows());
  L.strict.reserve(static_cast<std::size_t>(L.coef.rows()));
  RoundUpward up;
  for (std::size_t s = 0; s < segments; ++s)
    for (Eigen::Index q = 0; q < n; ++q) {
      const Eigen::Index row = static_cast<Eigen::Index>(s) * n + q;
      const double* c = X.tube(s, q);
      for (Eigen::Index l = 0; l < 2 * mi; ++l) L.coef(row, l) = c[l];
      L.rhs(row) = -(c[2 * mi] - X.b(q));
      L.strict.push_back(X.strict[static_cast<std::size_t>(q)]);
    }
  return L;
}

// known_x: the X_i rows of this tube and `from`, from an earlier table (they do not depend on
// the target); null: they are built here.
// base_tube: a tube with the same maps, whose cached rows give α and d (the base tube of a split
// table).
std::shared_ptr<PairTable> build(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube, bool use_axis,
                                 std::shared_ptr<const XRows> known_x = nullptr, const ModeTube* base_tube = nullptr) {
  auto T = std::make_shared<PairTable>();
  const Eigen::Index mi = from.reference_dim(), mj = to.reference_dim();
  T->mi = mi;
  T->mj = mj;
  {
    std::lock_guard<std::mutex> lock(tube.cache->mutex);
    if (!tube.cache->times) tube.cache->times = std::make_shared<const std::vector<double>>(tube.times);
    T->times = SampleTimes(tube.cache->times);
  }
  T->samples = tube.times.size();
  TargetRows tr = target_rows(from, to.initial_base, to.initial_shift, fmt::format("S_{}", to.name), true, 32);
  if (tr.structural_fail) {
    T->structural_fail = true;
    T->structural_reason = tr.structural_reason;
    return T;
  }
  if (tr.unsupported) {
    T->unsupported = true;
    T->unsupported_reason = tr.unsupported_reason;
    return T;
  }
  // Balls tested per time need the tube's map to vanish on their coordinates.
  bool balls_ok = true;
  for (const auto& b : tr.balls)
    for (auto p : b.pos) {
      if (tube.E.row(p).cwiseAbs().maxCoeff() != 0.0) balls_ok = false;
      if (tube.S.size() && tube.S.cwiseAbs().maxCoeff() != 0.0)
        for (std::size_t s = 0; s < tube.size(); ++s)
          if ((tube.phi_mid[s].row(p).cwiseAbs() + tube.phi_rad[s].row(p)).maxCoeff() != 0.0) {
            balls_ok = false;
            break;
          }
    }
  if (!balls_ok) tr = target_rows(from, to.initial_base, to.initial_shift, fmt::format("S_{}", to.name), false, 32);
  T->target_approximation =
      "inner: boxes and polytopes as given (open rows strict), 2-D balls -> inscribed 32-gon (apothem x0.9952), "
      "other balls -> inscribed cube; balls not moving with r tested per time by a sufficient zonotope-in-ball test";
  const Eigen::MatrixXd no_shift(from.state_dim(), 0);
  TargetRows xr = target_rows(from, from.constraints, no_shift, fmt::format("X_{}", from.name), false, 32);
  for (std::size_t q = 0; q < tr.outer.size(); ++q) {
    T->out_a.push_back(tr.outer[q].a);
    T->out_ar.push_back(tr.outer[q].ar);
    T->out_b.push_back(tr.outer[q].b);
  }
  for (const auto& r : tr.inner) {
    T->in_a.push_back(r.a);
    T->in_ar.push_back(r.ar);
    T->in_b.push_back(r.b);
  }
  for (const auto& r : xr.inner) {
    T->x_a.push_back(r.a);
    T->x_b.push_back(r.b);
  }
  for (const auto& r : xr.outer) {
    if (r.ar.size() && r.ar.cwiseAbs().maxCoeff() != 0.0) continue;  // X_i does not move with r
    T->xout_a.push_back(r.a);
    T->xout_b.push_back(r.b);
  }
  // Fast equilibrium witness: x*_T(r_i) = offset_T + E_T r_i, linear in r_i.
  if (tube.zero_disturbance_admissible) {
    T->eq_fast = true;
    const TargetRows base = target_rows(from, from.initial_base, from.initial_shift, "S_i", false, 32);
    RowBuilder eqi(mi, mj), eqo(mi, mj);
    const Eigen::VectorXd zj = Eigen::VectorXd::Zero(mj);
    // a·(offset + E r_i) + ar·r_i <= b  (inner rows of S_i: all hold => inside)
    for (const auto& r : base.inner) {
      const Eigen::VectorXd alpha = tube.E.transpose() * r.a + r.ar;
      const Eigen::VectorXd t1 = abs_t_mul(tube.E, r.a);
      Eigen::VectorXd di;
      double rhs;
      {
        RoundUpward up;
        di = t1 * gamma_n(r.a.size() + 2) + r.ar.cwiseAbs() * gamma_n(8);
        double ao = 0.0;  // upper bound of a·offset
        for (Eigen::Index q = 0; q < r.a.size(); ++q) ao += r.a(q) * tube.offset(q);
        rhs = -((ao - r.b) + std::abs(r.b) * kUnitMargin());
      }
      eqi.add(alpha, di, zj, zj, rhs, r.strict);
    }
    // lower(a·(offset + E r_i) + ar·r_j) > b  <=>  upper(−a·E r_i − ar·r_j) < a·offset − b
    for (const auto& r : tr.outer) {
      const Eigen::VectorXd alpha = tube.E.transpose() * r.a;
      const Eigen::VectorXd t1 = abs_t_mul(tube.E, r.a);
      Eigen::VectorXd di, dj;
      double rhs;
      {
        RoundUpward up;
        di = t1 * gamma_n(r.a.size() + 1);
        dj = mj > 0 ? (r.ar.cwiseAbs() * gamma_n(8)).eval() : zj;
        double ao = 0.0;  // upper bound of −(a·offset)
        for (Eigen::Index q = 0; q < r.a.size(); ++q) ao += (-r.a(q)) * tube.offset(q);
        rhs = -(ao + r.b + std::abs(r.b) * kUnitMargin());
      }
      eqo.add(-alpha, di, mj > 0 ? (-r.ar).eval() : zj, dj, rhs, true);
    }
    T->eq_in = eqi.finish();
    T->eq_out = eqo.finish();
  }
  const std::size_t K = tube.size();
  T->n_in = static_cast<Eigen::Index>(tr.inner.size());
  T->n_x = static_cast<Eigen::Index>(xr.inner.size());
  T->n_out = static_cast<Eigen::Index>(tr.outer.size());
  T->time_ok.assign(K, 1);
  // The tube's shared samples, or (a split table's tube, or use_axis = false: a test's
  // reference for the shared path) the sets streamed once per kind.
  const AxisSamples* ax = use_axis && !base_tube ? &axis_samples(tube) : nullptr;
  const DirectionSource source{tube, ax, base_tube, mi};
  std::vector<Eigen::VectorXd> in_dirs, seg_dirs;
  T->in = target_side(tr.inner, false, mi, mj, tube.reference_origin, in_dirs);
  T->in.dirs = source(false, in_dirs);
  T->out = target_side(tr.outer, true, mi, mj, tube.reference_origin, seg_dirs);
  std::optional<SampledRows> X;
  if (!known_x) X = target_side(xr.inner, false, mi, mj, tube.reference_origin, seg_dirs);
  auto seg = source(true, seg_dirs);  // the rows of out, then those of X
  T->out.dirs.assign(seg.begin(), seg.begin() + T->n_out);
  if (known_x) {
    T->x = std::move(known_x);
  } else {
    X->dirs.assign(seg.begin() + T->n_out, seg.end());
    auto x = std::make_shared<XRows>();
    x->rows = x_rows_of(*X, K == 0 ? 0 : K - 1);
    T->x = std::move(x);
  }
  // Balls that do not move with r: a sufficient test per time on the point sets.
  for (std::size_t s = 0; s < K && !tr.balls.empty(); ++s) {
    std::optional<Zonotope> Zloc;
    if (!ax) Zloc = tube.point_set(s);
    const Zonotope* Z = ax ? &ax->point_sets[s] : &*Zloc;
    for (const auto& b : tr.balls) {
      const auto d = static_cast<Eigen::Index>(b.pos.size());
      Eigen::VectorXd c(d);
      Eigen::MatrixXd G(d, Z->num_generators());
      for (Eigen::Index l = 0; l < d; ++l) {
        c(l) = Z->center()(b.pos[static_cast<std::size_t>(l)]);
        G.row(l) = Z->generators().row(b.pos[static_cast<std::size_t>(l)]);
      }
      // Sufficient test sup ||z - center|| < radius: the smaller of the triangle inequality and
      // the norm of the interval hull's farthest corner (upward rounding throughout).
      double tri = 0.0, corner = 0.0;
      {
        RoundUpward up;
        Eigen::VectorXd off(d);
        for (Eigen::Index l = 0; l < d; ++l) off(l) = std::max(c(l) - b.center(l), b.center(l) - c(l));
        double cn = 0.0;
        for (Eigen::Index l = 0; l < d; ++l) cn += off(l) * off(l);
        tri = std::sqrt(cn);
        Eigen::VectorXd hull = off;
        for (Eigen::Index j = 0; j < G.cols(); ++j) {
          double gn = 0.0;
          for (Eigen::Index l = 0; l < d; ++l) {
            gn += G(l, j) * G(l, j);
            hull(l) += std::abs(G(l, j));
          }
          tri += std::sqrt(gn);
        }
        double hn = 0.0;
        for (Eigen::Index l = 0; l < d; ++l) hn += hull(l) * hull(l);
        corner = std::sqrt(hn);
      }
      const double bound = std::min(tri, corner);
      if (!(b.strict ? bound < b.radius : bound <= b.radius)) T->time_ok[s] = 0;
    }
  }
  return T;
}

}  // namespace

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

std::shared_ptr<const PairTable> build_pair_table(const SetpointMode& from, const SetpointMode& to,
                                                  const ModeTube& tube, bool use_axis) {
  return build(from, to, tube, use_axis);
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

void drop_pair_table(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube) {
  if (!tube.cache) return;
  const std::string key = fingerprint(from) + "|" + fingerprint(to);
  std::lock_guard<std::mutex> lock(tube.cache->mutex);
  tube.cache->tables.erase(key);
}

std::shared_ptr<const PairTable> outer_table(const SetpointMode& from, const SetpointMode& to) {
  auto T = std::make_shared<PairTable>();
  T->mi = from.reference_dim();
  T->mj = to.reference_dim();
  const TargetRows tr = target_rows(from, to.initial_base, to.initial_shift, fmt::format("S_{}", to.name), false, 32);
  T->structural_fail = tr.structural_fail;
  T->structural_reason = tr.structural_reason;
  T->unsupported = tr.unsupported;
  T->unsupported_reason = tr.unsupported_reason;
  if (tr.structural_fail || tr.unsupported) return T;
  for (const auto& r : tr.outer) {
    T->out_a.push_back(r.a);
    T->out_ar.push_back(r.ar);
    T->out_b.push_back(r.b);
  }
  return T;
}

std::shared_ptr<const PairTable> pair_table(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube) {
  if (!tube.cache) throw std::invalid_argument("consistency: the tube was not computed by mode_tube");
  const std::string key = fingerprint(from) + "|" + fingerprint(to);
  {
    std::lock_guard<std::mutex> lock(tube.cache->mutex);
    auto it = tube.cache->tables.find(key);
    if (it != tube.cache->tables.end()) return it->second;
  }
  // States of S_i already in S_j need no tube: when the rest is one box part, start from it.
  std::shared_ptr<PairTable> table;
  std::string note;
  if (auto rest = outside_part(from, to, from.references.lower(), from.references.upper(), to.references.lower(),
                               to.references.upper(), note)) {
    // Its tube differs from this one in the initial set only: the same maps. Targets whose rest
    // parts are equal (many, in a large library) share that tube, its rows and its X_i rows.
    std::uint64_t h = 1469598103934665603ULL;
    mix_set(h, *rest);
    const std::string rest_key = fmt::format("{}|{:016x}", fingerprint(from), h);
    std::shared_ptr<const ModeTube> part;
    {
      std::lock_guard<std::mutex> lock(tube.cache->mutex);
      auto it = tube.cache->split_tubes.find(rest_key);
      if (it != tube.cache->split_tubes.end()) part = it->second;
    }
    if (!part) {
      auto made = std::make_shared<const ModeTube>(with_initial_base(tube, from, *rest));
      std::lock_guard<std::mutex> lock(tube.cache->mutex);
      part = tube.cache->split_tubes.emplace(rest_key, std::move(made)).first->second;
    }
    const std::string x_key = std::to_string(to.reference_dim());
    std::shared_ptr<const XRows> known_x;
    {
      std::lock_guard<std::mutex> lock(part->cache->mutex);
      auto it = part->cache->x_rows.find(x_key);
      if (it != part->cache->x_rows.end()) known_x = it->second;
    }
    table = build(from, to, *part, true, known_x, &tube);
    {
      std::lock_guard<std::mutex> lock(part->cache->mutex);
      if (table->x) part->cache->x_rows.emplace(x_key, table->x);
    }
    table->split = true;
    table->split_note = std::move(note);
  } else {
    // The X_i rows depend on the tube, on `from` and on mj only (their r_j columns are zero):
    // one copy (with its XFailureCache) serves all of the tube's unsplit tables with that mj.
    const std::string x_key = fingerprint(from) + "|" + std::to_string(to.reference_dim());
    std::shared_ptr<const XRows> known_x;
    {
      std::lock_guard<std::mutex> lock(tube.cache->mutex);
      auto it = tube.cache->x_rows.find(x_key);
      if (it != tube.cache->x_rows.end()) known_x = it->second;
    }
    table = build(from, to, tube, true, known_x);
    std::lock_guard<std::mutex> lock(tube.cache->mutex);
    // (a structural or unsupported table has none: it must not stand for the tube's X_i rows)
    if (table->x) tube.cache->x_rows.emplace(x_key, table->x);
  }
  std::lock_guard<std::mutex> lock(tube.cache->mutex);
  auto [it, inserted] = tube.cache->tables.emplace(key, std::move(table));
  (void)inserted;
  return it->second;
}

FastPaths& fast_paths() {
  thread_local FastPaths p;
  return p;
}

}  // namespace switchyard::reach::detail
