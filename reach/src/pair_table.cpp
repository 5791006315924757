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

#include "direction_rows.hpp"
#include "internal.hpp"

namespace switchyard::reach::detail {
namespace {

// Upper bound of |v|ᵀ|M| (as a vector over M's columns).
Eigen::VectorXd abs_t_mul(const Eigen::MatrixXd& M, const Eigen::VectorXd& v) {
  RoundUpward up;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(M.cols());
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i) r(j) += std::abs(M(i, j)) * std::abs(v(i));
  return r;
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

// The fast equilibrium witness's rows (PairTable::eq_fast, docs/reach.md, "Verdicts"):
// x*_T(r_i) = offset_T + E_T r_i is linear in r_i. Precondition: w = 0 admissible.
void equilibrium_rows(const SetpointMode& from, const ModeTube& tube, const TargetRows& tr, PairTable& table) {
  const Eigen::Index mi = table.mi, mj = table.mj;
  table.eq_fast = true;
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
  table.eq_in = eqi.finish();
  table.eq_out = eqo.finish();
}

// time_ok[s] = 0 where a ball of the target that does not move with r is not shown to contain
// the point set Z(t_s) (a sufficient test; ax: the tube's shared samples, or null to rebuild).
void ball_times(const ModeTube& tube, const AxisSamples* ax, const std::vector<BallBlock>& balls, std::vector<char>& time_ok) {
  const std::size_t K = tube.size();
  for (std::size_t s = 0; s < K; ++s) {
    std::optional<Zonotope> Zloc;
    if (!ax) Zloc = tube.point_set(s);
    const Zonotope* Z = ax ? &ax->point_sets[s] : &*Zloc;
    for (const auto& b : balls) {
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
      if (!(b.strict ? bound < b.radius : bound <= b.radius)) time_ok[s] = 0;
    }
  }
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
  if (tube.zero_disturbance_admissible) equilibrium_rows(from, tube, tr, *T);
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
  if (!tr.balls.empty()) ball_times(tube, ax, tr.balls, T->time_ok);
  return T;
}

}  // namespace

std::shared_ptr<const PairTable> build_pair_table(const SetpointMode& from, const SetpointMode& to,
                                                  const ModeTube& tube, bool use_axis) {
  return build(from, to, tube, use_axis);
}

void drop_pair_table(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube) {
  if (!tube.cache) return;
  tube.cache->erase(tube.cache->tables, fingerprint(from) + "|" + fingerprint(to));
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

namespace {

// The table of (from, to) as pair_table caches it. States of S_i already in S_j need no tube:
// when the rest is one box part, the table starts from it (a split table). Its tube differs
// from this one in the initial set only: the same maps. Targets whose rest parts are equal
// (many, in a large library) share that tube, its rows and its X_i rows. The X_i rows depend on
// the tube, on `from` and on mj only (their r_j columns are zero): one copy (with its
// XFailureCache) serves all of the tube's tables with that mj. (A structural or unsupported
// table has none: it must not stand for the tube's X_i rows.)
std::shared_ptr<const PairTable> make_table(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube) {
  std::string note;
  auto rest = outside_part(from, to, from.references.lower(), from.references.upper(), to.references.lower(),
                           to.references.upper(), note);
  if (!rest) {
    const std::string x_key = fingerprint(from) + "|" + std::to_string(to.reference_dim());
    auto table = build(from, to, tube, true, tube.cache->find(tube.cache->x_rows, x_key).value_or(nullptr));
    if (table->x) tube.cache->put(tube.cache->x_rows, x_key, table->x);
    return table;
  }
  const std::shared_ptr<const ModeTube> part = tube.cache->find_or_make(
      tube.cache->split_tubes, fmt::format("{}|{:016x}", fingerprint(from), content_hash(*rest)),
      [&] { return std::make_shared<const ModeTube>(with_initial_base(tube, from, *rest)); });
  const std::string x_key = std::to_string(to.reference_dim());
  auto table = build(from, to, *part, true, part->cache->find(part->cache->x_rows, x_key).value_or(nullptr), &tube);
  if (table->x) part->cache->put(part->cache->x_rows, x_key, table->x);
  table->split = true;
  table->split_note = std::move(note);
  return table;
}

}  // namespace

std::shared_ptr<const PairTable> pair_table(const SetpointMode& from, const SetpointMode& to, const ModeTube& tube) {
  if (!tube.cache) throw std::invalid_argument("consistency: the tube was not computed by mode_tube");
  return tube.cache->find_or_make(tube.cache->tables, fingerprint(from) + "|" + fingerprint(to),
                                  [&] { return make_table(from, to, tube); });
}

}  // namespace switchyard::reach::detail
