// The reach tube of one mode. Representation and soundness argument: docs/reach.md, "Tubes".
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/tube_limits.hpp>

#include "set_stream.hpp"
#include <switchyard/sets/small_product.hpp>

#include <algorithm>

#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <cstdlib>

#include <fmt/format.h>

#include "internal.hpp"
#include "pair_table.hpp"

namespace switchyard::reach {
namespace {

using detail::gamma_n;
using detail::kInf;
using detail::kUnitMargin;

// |c| + |G| 1, an upper bound of the absolute values over the zonotope (upward rounding).
Eigen::VectorXd abs_hull(const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& G) {
  RoundUpward up;
  Eigen::VectorXd r = c.cwiseAbs();
  for (Eigen::Index j = 0; j < G.cols(); ++j) r += G.col(j).cwiseAbs();
  return r;
}

// Upper bound of |M| v for nonnegative v (upward rounding); M may have any sign.
Eigen::VectorXd abs_mul(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::VectorXd>& v) {
  RoundUpward up;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(M.rows());
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i) r(i) += std::abs(M(i, j)) * v(j);
  return r;
}

Eigen::MatrixXd abs_mul_mat(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::Ref<const Eigen::MatrixXd>& N) {
  RoundUpward up;
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(M.rows(), N.cols());
  for (Eigen::Index j = 0; j < N.cols(); ++j)
    for (Eigen::Index l = 0; l < M.cols(); ++l) {
      const double nl = std::abs(N(l, j));
      if (nl == 0.0) continue;
      for (Eigen::Index i = 0; i < M.rows(); ++i) r(i, j) += std::abs(M(i, l)) * nl;
    }
  return r;
}

/// Inter-sample factors from kSub sub-steps σ = δ/kSub (Φ(jσ) by chained interval products,
/// exact in real arithmetic), entrywise, upward rounding; each is also capped by the single-step
/// bound (e^{|A|δ} based) it replaces, so it is never coarser:
///   Iint ≥ ∫_0^δ |e^{As}| ds   (Σ_j σ |Φ(jσ)| e^{|A|σ}; cap δ(I + F1)),
///   D    ≥ sup_{τ≤δ} |Φ(τ) − I| (Φ(τ) − I = A Γ(τ): |A| Iint; cap F1),
///   H    ≥ sup_{τ≤δ} |Φ(τ) − I − (τ/δ)(Φ_δ − I)|; cap F2. For τ = jσ + u, u ∈ [0, σ]:
///          Φ(τ) − I − (τ/δ)(Φ_δ − I) = X_j + Φ(jσ)(Φ(u) − I) − (u/δ)(Φ_δ − I),
///          X_j = Φ(jσ) − I − (j/kSub)(Φ_δ − I), so |·| ≤ |X_j| + |Φ(jσ)| F1(σ) + |Φ_δ − I|/kSub.
/// For a stiff A (|A|δ ≈ 1.8 in the helicopter's attitude loop) e^{|A|δ} − I ≈ 5 while the
/// true sup |Φ(τ) − I| is a fraction of it.
struct SegmentFactors {
  Eigen::MatrixXd Iint, D, H;
};

SegmentFactors segment_factors(const Eigen::MatrixXd& A, const MatrixEnclosure& phi_delta, const Eigen::MatrixXd& F1,
                               const Eigen::MatrixXd& F2, double delta) {
  const Eigen::Index k = A.rows();
  constexpr int kSub = 16;
  const double sigma = delta / kSub;  // exact (power of two)
  const auto [F1s, F2s] = abs_exp_remainders(A, sigma);
  (void)F2s;
  const MatrixEnclosure ps = expm_enclosure(A, sigma);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(k, k);
  MatrixEnclosure P{I, Eigen::MatrixXd::Zero(k, k)};  // Φ(jσ)
  Eigen::MatrixXd Isum = Eigen::MatrixXd::Zero(k, k);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(k, k);
  Eigen::MatrixXd absPdm1;  // ≥ |Φ_δ − I|
  {
    RoundUpward up;
    absPdm1 = (phi_delta.mid - I).cwiseAbs() + phi_delta.rad + (phi_delta.mid.cwiseAbs() + I) * kUnitMargin();
  }
  for (int j = 0; j < kSub; ++j) {
    const double s = static_cast<double>(j) / kSub;  // exact
    const Eigen::MatrixXd X = P.mid - I - s * (phi_delta.mid - I);
    MatrixEnclosure Q{P.mid * ps.mid, Eigen::MatrixXd()};  // Φ((j+1)σ) = Φ(jσ) Φ(σ), nearest
    RoundUpward up;
    const Eigen::MatrixXd absP = P.mid.cwiseAbs() + P.rad;
    Isum += (absP + absP * F1s) * sigma;
    const Eigen::MatrixXd absX = X.cwiseAbs() + P.rad + phi_delta.rad * s +
                                 (P.mid.cwiseAbs() + phi_delta.mid.cwiseAbs() + 2.0 * I) * (4.0 * kUnitMargin());
    H = H.cwiseMax(absX + absP * F1s + absPdm1 * (1.0 / kSub));
    const Eigen::MatrixXd ax = P.mid.cwiseAbs(), ay = ps.mid.cwiseAbs();
    Q.rad = ax * ps.rad + P.rad * (ay + ps.rad) + (ax * ay) * gamma_n(k);
    Q.rad.array() += detail::underflow_pad(k);
    P = std::move(Q);
  }
  SegmentFactors f;
  RoundUpward up;
  Isum *= 1.0 + 1e-12;
  const Eigen::MatrixXd capI = (I + F1) * delta * (1.0 + 1e-12);
  f.Iint = Isum.cwiseMin(capI);
  Eigen::MatrixXd D = A.cwiseAbs() * f.Iint;
  D *= 1.0 + 1e-12;
  f.D = D.cwiseMin(F1);
  H *= 1.0 + 1e-12;
  f.H = H.cwiseMin(F2);
  return f;
}

struct InputStep {
  Eigen::VectorXd c;    // Γ B c_W
  Eigen::MatrixXd G;    // Γ B G_W
  Eigen::VectorXd box;  // radius of the remaining error box
  Eigen::VectorXd seg;  // radius of a box enclosing V_τ, τ ∈ [0, δ] (centered at 0)
  Eigen::VectorXd cabs;  // |c|
  Eigen::VectorXd gabs;  // |G| 1 + box, rounded up
};

// The cumulative sums S_n = Σ_{l<n} Φ_l (midpoint and radius) and C_n ≥ Σ_{l<n} |Φ_l|,
// n = 0..N, k x k each, in one growing block: thousands of separate small matrices would make
// glibc return the freed heap to the system after every tube and fault it in again for the
// next (docs/reach.md, "What was tried").
class CumulativeSums {
 public:
  explicit CumulativeSums(Eigen::Index k) : k_(k) {}
  /// Room for n sums without moving the block (it is megabytes for long horizons).
  void reserve(std::size_t n) { data_.reserve(n * 3 * kk()); }
  std::size_t size() const { return data_.size() / (3 * kk()); }
  Eigen::Map<const Eigen::MatrixXd> mid(std::size_t n) const { return at(n, 0); }
  Eigen::Map<const Eigen::MatrixXd> rad(std::size_t n) const { return at(n, 1); }
  Eigen::Map<const Eigen::MatrixXd> abs(std::size_t n) const { return at(n, 2); }
  /// Appends S_{N+1} (mid, rad) and C_{N+1}; invalidates the maps returned before.
  void push(const Eigen::MatrixXd& m, const Eigen::MatrixXd& r, const Eigen::MatrixXd& a) {
    for (const Eigen::MatrixXd* x : {&m, &r, &a}) data_.insert(data_.end(), x->data(), x->data() + kk());
  }

 private:
  std::size_t kk() const { return static_cast<std::size_t>(k_ * k_); }
  Eigen::Map<const Eigen::MatrixXd> at(std::size_t n, std::size_t which) const {
    return Eigen::Map<const Eigen::MatrixXd>(data_.data() + (3 * n + which) * kk(), k_, k_);
  }
  Eigen::Index k_;
  std::vector<double> data_;
};

InputStep make_input_step(const Eigen::MatrixXd& B, const Zonotope& W, const ExpAndIntegral& ei,
                          const Eigen::MatrixXd& F1, const SegmentFactors& sf, double delta) {
  InputStep s;
  const Eigen::Index k = B.rows();
  const Eigen::VectorXd Bc = B * W.center();
  const Eigen::MatrixXd BG = B * W.generators();
  s.c = ei.gamma.mid * Bc;
  s.G = ei.gamma.mid * BG;
  const Eigen::VectorXd absBc = Bc.cwiseAbs();
  const Eigen::VectorXd absBG1 = abs_hull(Eigen::VectorXd::Zero(k), BG);
  // Error of fl(B c_W), fl(B G_W): γ_p |B| (|c_W| + |G_W| 1).
  const Eigen::VectorXd eB = abs_mul(B, abs_hull(W.center(), W.generators())) * gamma_n(B.cols());
  const Eigen::VectorXd magB = [&] {
    RoundUpward up;
    return (absBc + absBG1 + eB).eval();
  }();
  const Eigen::MatrixXd absGamma = [&] {
    RoundUpward up;
    return (ei.gamma.mid.cwiseAbs() + ei.gamma.rad).eval();
  }();
  const Eigen::VectorXd t1 = abs_mul(ei.gamma.rad, magB);
  const Eigen::VectorXd t2 = abs_mul(absGamma, eB);
  const Eigen::VectorXd t3 = abs_mul(ei.gamma.mid, magB) * gamma_n(k);
  // Time-varying w = c + G β(s): the error against Γ B G β̄ (β̄ the mean of β) is
  // ∫ (e^{A(δ−s)} − Γ/δ) B G β(s) ds, and |e^{Au} − Γ/δ| ≤ |e^{Au} − I| + |Γ/δ − I| ≤ 2D (and ≤ F1).
  const Eigen::MatrixXd Fw = [&] {
    RoundUpward up;
    return F1.cwiseMin(sf.D * 2.0).eval();
  }();
  (void)delta;
  const Eigen::VectorXd t4 = abs_mul(Fw, absBG1 + eB);
  // ∫_0^τ e^{A(τ−s)} B w(s) ds, τ ≤ δ: |·| ≤ ∫_0^δ |e^{Au}| du |B w| ≤ Iint |B w| (Iint ≤ δ(I + F1)).
  const Eigen::VectorXd t5 = abs_mul(sf.Iint, magB);
  {
    RoundUpward up;
    s.box = t1 + t2 + t3 + t4 * delta;
    s.seg = t5 * (1.0 + 4.0 * gamma_n(k));
    s.box.array() += detail::underflow_pad(k);
  }
  s.cabs = s.c.cwiseAbs();
  {
    RoundUpward up;
    s.gabs = abs_hull(Eigen::VectorXd::Zero(k), s.G) + s.box;
  }
  return s;
}

// The terms of the reference origin r0: o = offset_T − S r0 (subtracted from base_T to give
// Y0) and c = offset_T + E_T r0 (the constant of Z), each with an elementwise error radius.
struct OriginTerms {
  Eigen::VectorXd y0_sub, y0_sub_err, center, center_err;
};
OriginTerms origin_terms(const Eigen::VectorXd& offset, const Eigen::MatrixXd& E, const Eigen::MatrixXd& S,
                         const Eigen::VectorXd& r0) {
  OriginTerms o;
  const Eigen::Index k = offset.size();
  if (r0.size() == 0 || r0.cwiseAbs().maxCoeff() == 0.0) {
    o.y0_sub = o.center = offset;
    o.y0_sub_err = o.center_err = Eigen::VectorXd::Zero(k);
    return o;
  }
  const Eigen::VectorXd sr = S * r0, er = E * r0;
  o.y0_sub = offset - sr;
  o.center = offset + er;
  const Eigen::VectorXd ar = r0.cwiseAbs();
  const Eigen::VectorXd sabs = abs_mul(S, ar), eabs = abs_mul(E, ar);
  RoundUpward up;
  o.y0_sub_err = sabs * gamma_n(r0.size()) + (offset.cwiseAbs() + sr.cwiseAbs()) * kUnitMargin();
  o.center_err = eabs * gamma_n(r0.size()) + (offset.cwiseAbs() + er.cwiseAbs()) * kUnitMargin();
  return o;
}

// Y0: an outer zonotope of base_T − o (tracked coordinates of `mode`; o = offset ± offset_err,
// elementwise), reduced to order max_order / 2; and how it approximates the base set.
struct InitialZonotope {
  Eigen::VectorXd center;
  Eigen::MatrixXd generators;
  std::string approximation;
};
InitialZonotope initial_zonotope(const SetpointMode& mode, const ProductSet& base, const Eigen::VectorXd& offset,
                                 const Eigen::VectorXd& offset_err, const TubeOptions& opt) {
  const Eigen::Index k = static_cast<Eigen::Index>(mode.tracked.size());
  const auto tp = detail::tracked_position(mode);
  Eigen::VectorXd c0 = Eigen::VectorXd::Zero(k);
  std::vector<Eigen::VectorXd> gens;
  std::vector<std::string> approx;
  for (const auto& entry : base.blocks()) {
    const auto& C = entry.coords;
    const auto d = static_cast<Eigen::Index>(C.size());
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, Box>) {
            for (Eigen::Index l = 0; l < d; ++l) {
              const Eigen::Index p = tp[static_cast<std::size_t>(C[static_cast<std::size_t>(l)])];
              if (p < 0) continue;
              const double lo = s.lower()(l), hi = s.upper()(l);
              if (!std::isfinite(lo) || !std::isfinite(hi))
                throw std::invalid_argument(fmt::format("mode_tube: mode '{}': the initial set is unbounded on {}",
                                                        mode.name, detail::coord_name(mode, C[static_cast<std::size_t>(l)])));
              const double mid = lo + 0.5 * (hi - lo);
              double rad;
              {
                RoundUpward up;
                rad = std::max(hi - mid, mid - lo);
              }
              c0(p) = mid;
              if (rad > 0) {
                Eigen::VectorXd g = Eigen::VectorXd::Zero(k);
                g(p) = rad;
                gens.push_back(g);
              }
            }
          } else if constexpr (std::is_same_v<T, Ball>) {
            std::vector<Eigen::Index> pos;
            for (auto c : C) pos.push_back(tp[static_cast<std::size_t>(c)]);
            for (Eigen::Index l = 0; l < d; ++l) c0(pos[static_cast<std::size_t>(l)]) = s.center()(l);
            const double rho = s.radius();
            if (d == 2) {
              const int q = opt.ball_generators;
              const double len = rho * std::tan(std::numbers::pi / (2.0 * q)) * (1.0 + 1e-9);
              for (int j = 0; j < q; ++j) {
                const double th = std::numbers::pi * j / q;
                Eigen::VectorXd g = Eigen::VectorXd::Zero(k);
                g(pos[0]) = len * std::cos(th);
                g(pos[1]) = len * std::sin(th);
                gens.push_back(g);
              }
              approx.push_back(fmt::format("2-D ball of radius {} -> regular {}-gon (circumradius x{:.4f})", rho, 2 * q,
                                           1.0 / std::cos(std::numbers::pi / (2.0 * q))));
            } else {
              for (Eigen::Index l = 0; l < d; ++l) {
                Eigen::VectorXd g = Eigen::VectorXd::Zero(k);
                g(pos[static_cast<std::size_t>(l)]) = rho * (1.0 + 1e-12);
                gens.push_back(g);
              }
              approx.push_back(fmt::format("{}-D ball of radius {} -> its bounding box (corners x{:.4f})", d, rho,
                                           std::sqrt(static_cast<double>(d))));
            }
          } else if constexpr (std::is_same_v<T, Zonotope>) {
            std::vector<Eigen::Index> pos;
            for (auto c : C) pos.push_back(tp[static_cast<std::size_t>(c)]);
            for (Eigen::Index l = 0; l < d; ++l) c0(pos[static_cast<std::size_t>(l)]) = s.center()(l);
            for (Eigen::Index j = 0; j < s.num_generators(); ++j) {
              Eigen::VectorXd g = Eigen::VectorXd::Zero(k);
              for (Eigen::Index l = 0; l < d; ++l) g(pos[static_cast<std::size_t>(l)]) = s.generators()(l, j);
              gens.push_back(g);
            }
          } else {
            throw std::invalid_argument(fmt::format(
                "mode_tube: mode '{}': HPolytope blocks in the initial set are not supported (use Box, Ball or Zonotope)",
                mode.name));
          }
        },
        entry.set);
  }
  // Subtract the offset; the rounding error goes to an axis box.
  Eigen::VectorXd y0c = c0 - offset;
  Eigen::VectorXd err;
  {
    RoundUpward up;
    err = (c0.cwiseAbs() + offset.cwiseAbs()) * kUnitMargin() + offset_err;
  }
  Eigen::MatrixXd Y0G(k, static_cast<Eigen::Index>(gens.size()) + k);
  for (std::size_t j = 0; j < gens.size(); ++j) Y0G.col(static_cast<Eigen::Index>(j)) = gens[j];
  Y0G.rightCols(k) = err.asDiagonal();
  {
    // Drop zero columns.
    std::vector<Eigen::Index> keep;
    for (Eigen::Index j = 0; j < Y0G.cols(); ++j)
      if (Y0G.col(j).cwiseAbs().maxCoeff() > 0) keep.push_back(j);
    Eigen::MatrixXd T(k, static_cast<Eigen::Index>(keep.size()));
    for (std::size_t j = 0; j < keep.size(); ++j) T.col(static_cast<Eigen::Index>(j)) = Y0G.col(keep[j]);
    Y0G = std::move(T);
  }
  const double half_order = std::max(1.0, 0.5 * opt.max_order);
  if (static_cast<double>(Y0G.cols()) > half_order * static_cast<double>(k)) {
    Zonotope red = reduce_order(Zonotope(y0c, Y0G), half_order);
    Y0G = red.generators();
    approx.push_back(fmt::format("initial zonotope reduced to order {}", half_order));
  }
  return {std::move(y0c), std::move(Y0G),
          approx.empty() ? std::string("exact (boxes/zonotopes)") : fmt::format("{}", fmt::join(approx, "; "))};

}

}  // namespace

ModeTube with_initial_base(const ModeTube& tube, const SetpointMode& mode, const ProductSet& base) {
  if (tube.mode_name != mode.name || tube.k != static_cast<Eigen::Index>(mode.tracked.size()))
    throw std::invalid_argument(fmt::format("with_initial_base: the tube belongs to '{}', not '{}'", tube.mode_name, mode.name));
  if (base.dim() != mode.state_dim())
    throw std::invalid_argument(fmt::format("with_initial_base: mode '{}': the base set has dimension {}, expected {}",
                                            mode.name, base.dim(), mode.state_dim()));
  ModeTube t = tube;
  const OriginTerms ot = origin_terms(tube.offset, tube.E, tube.S, tube.reference_origin);
  const InitialZonotope y0 = initial_zonotope(mode, base, ot.y0_sub, ot.y0_sub_err, tube.options);
  t.y0_center = y0.center;
  t.y0_generators = y0.generators;
  t.initial_approximation = y0.approximation;
  t.cache = std::make_shared<detail::TubeCache>();
  return t;
}

Zonotope ModeTube::point_set(std::size_t sample) const {
  if (sample >= phi_mid.size()) throw std::out_of_range("ModeTube::point_set: no such sample");
  const PhiView P = phi(sample);
  Eigen::VectorXd c = center_offset + P.mid * y0_center + v_center[sample];
  const Eigen::Index g0 = y0_generators.cols();
  const Eigen::Index gv = sample == 0 ? 0 : k;  // V(t_0) = {0}
  Eigen::MatrixXd G(k, g0 + gv + k);
  G.leftCols(g0) = P.mid * y0_generators;
  if (gv > 0) G.middleCols(g0, gv) = v_box[sample].asDiagonal();
  const Eigen::VectorXd y0abs = abs_hull(y0_center, y0_generators);
  Eigen::VectorXd box = abs_mul(P.rad, y0abs);
  const Eigen::VectorXd mag = abs_mul(P.mid, y0abs);
  const Eigen::VectorXd vabs = abs_hull(v_center[sample], Eigen::MatrixXd::Zero(k, 0));
  {
    RoundUpward up;
    box += mag * (2.0 * gamma_n(k + 2)) + (center_offset.cwiseAbs() + vabs) * (2.0 * gamma_n(2)) + center_offset_err;
    box.array() += detail::underflow_pad(k);
  }
  G.rightCols(k) = box.asDiagonal();
  return Zonotope(std::move(c), std::move(G));
}

MatrixEnclosure ModeTube::point_map(std::size_t sample) const {
  if (sample >= phi_mid.size()) throw std::out_of_range("ModeTube::point_map: no such sample");
  const PhiView P = phi(sample);
  MatrixEnclosure M{E + P.mid * S, abs_mul_mat(P.rad, S)};
  const Eigen::MatrixXd mag = abs_mul_mat(P.mid, S);
  RoundUpward up;
  M.rad += (mag + E.cwiseAbs()) * (2.0 * gamma_n(k + 1));
  return M;
}

Zonotope ModeTube::segment_set(std::size_t sample) const {
  if (sample + 1 >= phi_mid.size()) throw std::out_of_range("ModeTube::segment_set: no segment after the last sample");
  const PhiView P0 = phi(sample);
  const PhiView P1 = phi(sample + 1);
  const Eigen::MatrixXd Pm = 0.5 * (P0.mid + P1.mid);
  const Eigen::MatrixXd Pd = 0.5 * (P1.mid - P0.mid);
  const Eigen::Index g0 = y0_generators.cols();
  const Eigen::Index gv = sample == 0 ? 0 : k;  // V(t_0) = {0}
  Eigen::VectorXd c = center_offset + Pm * y0_center + v_center[sample];
  Eigen::MatrixXd G(k, 2 * g0 + 1 + gv + k);
  G.leftCols(g0) = Pm * y0_generators;
  G.col(g0) = Pd * y0_center;
  G.middleCols(g0 + 1, g0) = Pd * y0_generators;
  if (gv > 0) G.middleCols(2 * g0 + 1, gv) = v_box[sample].asDiagonal();
  const Eigen::VectorXd y0abs = abs_hull(y0_center, y0_generators);
  Eigen::VectorXd box = abs_mul(phi_seg_extra[sample], y0abs);
  const Eigen::VectorXd mag = abs_mul(P0.mid, y0abs) + abs_mul(P1.mid, y0abs);
  {
    RoundUpward up;
    box += v_seg_extra[sample] + mag * (2.0 * gamma_n(k + 2)) +
           (center_offset.cwiseAbs() + v_center[sample].cwiseAbs()) * (2.0 * gamma_n(2)) + center_offset_err;
    box.array() += detail::underflow_pad(k);
  }
  G.rightCols(k) = box.asDiagonal();
  Zonotope z(std::move(c), std::move(G));
  return z;
}

namespace detail {

namespace {
// abs_mul into r (resized): the same loops, without the allocation.
void abs_mul_into(const Eigen::Ref<const Eigen::MatrixXd>& M, const Eigen::VectorXd& v, Eigen::VectorXd& r) {
  RoundUpward up;
  r.setZero(M.rows());
  for (Eigen::Index j = 0; j < M.cols(); ++j)
    for (Eigen::Index i = 0; i < M.rows(); ++i) r(i) += std::abs(M(i, j)) * v(j);
}
}  // namespace

SetStream::SetStream(const ModeTube& tube, bool segments)
    : tube_(tube),
      segments_(segments),
      y0abs_(abs_hull(tube.y0_center, tube.y0_generators)),
      z_(Eigen::VectorXd(), Eigen::MatrixXd(), ::switchyard::detail::Unchecked{}) {
  // Y0's generators each with one non-zero entry (a box, the rest part of a split table)?
  const Eigen::MatrixXd& G = tube.y0_generators;
  for (Eigen::Index j = 0; j < G.cols(); ++j) {
    Eigen::Index p = -1;
    for (Eigen::Index i = 0; i < G.rows(); ++i)
      if (G(i, j) != 0.0) {
        if (p >= 0 || !std::isfinite(G(i, j))) {
          single_.clear();
          return;
        }
        p = i;
      }
    if (p < 0) {
      single_.clear();
      return;
    }
    single_.push_back(p);
  }
}

// out = P · y0_generators. With one non-zero entry g per generator (row p), every other term of
// the product's sums is an exact zero, so column j is P.col(p) · g: the product's values (up to
// the sign of zero entries, which no support reads), without its k³ operations.
void SetStream::mul_generators(const Eigen::Ref<const Eigen::MatrixXd>& P, Eigen::Ref<Eigen::MatrixXd> out) const {
  const Eigen::MatrixXd& G = tube_.y0_generators;
  if (single_.empty() && G.cols() > 0) {
    out.noalias() = P * G;
    return;
  }
  for (Eigen::Index j = 0; j < G.cols(); ++j) {
    const Eigen::Index p = single_[static_cast<std::size_t>(j)];
    out.col(j) = P.col(p) * G(p, j);
  }
}

const Zonotope& SetStream::at(std::size_t s) {
  const ModeTube& t = tube_;
  const Eigen::Index k = t.k, g0 = t.y0_generators.cols();
  const Eigen::Index gv = s == 0 ? 0 : k;  // V(t_0) = {0}
  auto [c, G] = std::move(z_).take();  // the last sample's storage
  if (!segments_) {
    if (s >= t.phi_mid.size()) throw std::out_of_range("SetStream: no such sample");
    const ModeTube::PhiView P = t.phi(s);
    // As point_set: c = center_offset + P.mid y0_center + v_center (the product first).
    prod_.noalias() = P.mid * t.y0_center;
    c = t.center_offset + prod_ + t.v_center[s];
    G.resize(k, g0 + gv + k);
    mul_generators(P.mid, G.leftCols(g0));
    if (gv > 0) G.middleCols(g0, gv) = t.v_box[s].asDiagonal();
    abs_mul_into(P.rad, y0abs_, box_);
    abs_mul_into(P.mid, y0abs_, mag_);
    {
      RoundUpward up;
      box_ += mag_ * (2.0 * gamma_n(k + 2)) + (t.center_offset.cwiseAbs() + t.v_center[s].cwiseAbs()) * (2.0 * gamma_n(2)) +
              t.center_offset_err;
      box_.array() += underflow_pad(k);
    }
    G.rightCols(k) = box_.asDiagonal();
  } else {
    if (s + 1 >= t.phi_mid.size()) throw std::out_of_range("SetStream: no segment after the last sample");
    const ModeTube::PhiView P0 = t.phi(s), P1 = t.phi(s + 1);
    pm_ = 0.5 * (P0.mid + P1.mid);
    pd_ = 0.5 * (P1.mid - P0.mid);
    prod_.noalias() = pm_ * t.y0_center;
    c = t.center_offset + prod_ + t.v_center[s];
    G.resize(k, 2 * g0 + 1 + gv + k);
    mul_generators(pm_, G.leftCols(g0));
    G.col(g0).noalias() = pd_ * t.y0_center;
    mul_generators(pd_, G.middleCols(g0 + 1, g0));
    if (gv > 0) G.middleCols(2 * g0 + 1, gv) = t.v_box[s].asDiagonal();
    abs_mul_into(t.phi_seg_extra[s], y0abs_, box_);
    abs_mul_into(P0.mid, y0abs_, mag_);
    abs_mul_into(P1.mid, y0abs_, mag1_);
    mag_ += mag1_;  // (round to nearest, as segment_set adds them)
    {
      RoundUpward up;
      box_ += t.v_seg_extra[s] + mag_ * (2.0 * gamma_n(k + 2)) +
              (t.center_offset.cwiseAbs() + t.v_center[s].cwiseAbs()) * (2.0 * gamma_n(2)) + t.center_offset_err;
      box_.array() += underflow_pad(k);
    }
    G.rightCols(k) = box_.asDiagonal();
  }
  z_ = Zonotope(std::move(c), std::move(G));
  return z_;
}

}  // namespace detail

MatrixEnclosure ModeTube::segment_map(std::size_t sample) const {
  if (sample + 1 >= phi_mid.size()) throw std::out_of_range("ModeTube::segment_map: no segment after the last sample");
  const PhiView P0 = phi(sample);
  const PhiView P1 = phi(sample + 1);
  const Eigen::MatrixXd Pm = 0.5 * (P0.mid + P1.mid);
  MatrixEnclosure M{E + Pm * S, Eigen::MatrixXd()};
  Eigen::MatrixXd spread;
  {
    RoundUpward up;
    spread = (P1.mid - P0.mid).cwiseAbs() * 0.5 + phi_seg_extra[sample];
    // rounding of Pm and of (P1 − P0)/2 itself
    spread += (P0.mid.cwiseAbs() + P1.mid.cwiseAbs()) * (2.0 * kUnitMargin());
  }
  M.rad = abs_mul_mat(spread, S);
  const Eigen::MatrixXd mag = abs_mul_mat(Pm, S);
  RoundUpward up;
  M.rad += (mag + E.cwiseAbs()) * (2.0 * gamma_n(k + 1));
  return M;
}

void ModeTube::clear_cache() { cache = std::make_shared<detail::TubeCache>(); }

Zonotope ModeTube::disturbance_set(std::size_t sample) const {
  if (sample == 0) return Zonotope(v_center.at(0));
  return Zonotope(v_center.at(sample), v_box.at(sample).asDiagonal());
}

ModeTube mode_tube(const SetpointMode& mode, const TubeOptions& opt) {
  validate(mode);
  check_tube_limits(mode, opt);
  const double delta = opt.step;
  const Eigen::Index k = static_cast<Eigen::Index>(mode.tracked.size());
  const Eigen::Index m = mode.reference_dim();
  const auto tp = detail::tracked_position(mode);
  ModeTube tube;
  tube.mode_name = mode.name;
  tube.k = k;
  tube.m = m;
  tube.tracked = mode.tracked;
  tube.offset.resize(k);
  tube.E.resize(k, m);
  tube.S.resize(k, m);
  for (Eigen::Index a = 0; a < k; ++a) {
    const Eigen::Index c = mode.tracked[static_cast<std::size_t>(a)];
    tube.offset(a) = mode.equilibrium_offset(c);
    tube.E.row(a) = mode.equilibrium_map.row(c);
    tube.S.row(a) = mode.initial_shift.row(c) - mode.equilibrium_map.row(c);
  }
  {
    // Reference origin r0: the centre of R_i (0 on unbounded coordinates, clamped into R_i).
    tube.reference_origin.resize(m);
    for (Eigen::Index l = 0; l < m; ++l) {
      const double lo = mode.references.lower()(l), hi = mode.references.upper()(l);
      tube.reference_origin(l) = std::isfinite(lo) && std::isfinite(hi) ? lo + 0.5 * (hi - lo) : std::clamp(0.0, lo, hi);
    }
    const OriginTerms ot = origin_terms(tube.offset, tube.E, tube.S, tube.reference_origin);
    tube.center_offset = ot.center;
    tube.center_offset_err = ot.center_err;
    const InitialZonotope y0 = initial_zonotope(mode, mode.initial_base, ot.y0_sub, ot.y0_sub_err, opt);
    tube.y0_center = y0.center;
    tube.y0_generators = y0.generators;
    tube.initial_approximation = y0.approximation;
  }
  tube.options = opt;
  const Eigen::VectorXd& y0c = tube.y0_center;
  const Eigen::MatrixXd& Y0G = tube.y0_generators;

  // --- matrices -------------------------------------------------------------------------------
  const Eigen::MatrixXd& A = mode.dynamics.A;
  const ExpAndIntegral ei = expm_and_integral(A, delta);
  // Named members, not a structured binding: lambdas below capture F1 (clang 14 cannot
  // capture structured bindings).
  const auto remainders = abs_exp_remainders(A, delta);
  const Eigen::MatrixXd& F1 = remainders.first;
  const Eigen::MatrixXd& F2 = remainders.second;
  const SegmentFactors sf = segment_factors(A, ei.phi, F1, F2, delta);
  // Disturbance pieces (and their interval-hull merges for steps that straddle a boundary).
  const auto& pieces = mode.dynamics.disturbance;
  const Eigen::MatrixXd& B = mode.dynamics.B;
  std::map<std::pair<std::size_t, std::size_t>, InputStep> steps;
  auto input_for = [&](std::size_t q0, std::size_t q1) -> const InputStep& {
    auto key = std::make_pair(q0, q1);
    auto it = steps.find(key);
    if (it != steps.end()) return it->second;
    Zonotope W = pieces[q0].set;
    if (q1 > q0) {
      Eigen::VectorXd lo = interval_hull(pieces[q0].set).lower(), hi = interval_hull(pieces[q0].set).upper();
      for (std::size_t q = q0 + 1; q <= q1; ++q) {
        const Box bq = interval_hull(pieces[q].set);
        lo = lo.cwiseMin(bq.lower());
        hi = hi.cwiseMax(bq.upper());
      }
      W = to_zonotope(Box(lo, hi));
    }
    return steps.emplace(key, make_input_step(B, W, ei, F1, sf, delta)).first->second;
  };
  for (const auto& piece : pieces) {
    const auto r = contains(piece.set, Eigen::VectorXd::Zero(piece.set.dim()));
    if (!r.holds()) tube.zero_disturbance_admissible = false;
  }
  auto piece_at = [&](double t) -> std::size_t {
    std::size_t q = 0;
    while (q + 1 < pieces.size() && !(t < pieces[q].until)) ++q;
    return q;
  };

  // --- Φ(t_k): anchors every kStride steps, short chains in between -------------------------
  constexpr int kStride = 16;
  // Products of enclosures: [Xm ± Xr][Ym ± Yr] ⊆ fl(Xm Ym) ± (|Xm| (Yr + γ_k |Ym|) + Xr (|Ym| + Yr)),
  // γ_k covering the rounding of fl(Xm Ym) in any summation order. The right factors (the
  // chain Φ(jδ), reused every step) and the left factor (the anchor, fixed for kStride steps)
  // carry those sums precomputed. The k x k products (k = the state dimension, small) are
  // coefficient-based (lazyProduct): no packing as in Eigen's blocked GEMM; under RoundUpward
  // every entry of a product of nonnegative matrices is an upper bound.
  struct Factor {
    MatrixEnclosure enc;
    Eigen::MatrixXd abs_mid;          // |mid|
    Eigen::MatrixXd abs_plus_rad;     // |mid| + rad, rounded up
    Eigen::MatrixXd rad_plus_gamma;   // rad + γ_k |mid|, rounded up
  };
  auto factor = [&](MatrixEnclosure e) {
    Factor f{std::move(e), Eigen::MatrixXd(), Eigen::MatrixXd(), Eigen::MatrixXd()};
    f.abs_mid = f.enc.mid.cwiseAbs();
    RoundUpward up;
    f.abs_plus_rad = f.abs_mid + f.enc.rad;
    f.rad_plus_gamma = f.enc.rad + f.abs_mid * gamma_n(k);
    return f;
  };
  // small_product sums in lazyProduct's order (the same values), with AVX where available.
  Eigen::MatrixXd mul_work(k, k);
  auto mul_enc_into = [&](const Factor& X, const Factor& Y, MatrixEnclosure& Z) {
    small_product(X.enc.mid, Y.enc.mid, Z.mid);
    RoundUpward up;
    small_product(X.abs_mid, Y.rad_plus_gamma, Z.rad);
    small_product(X.enc.rad, Y.abs_plus_rad, mul_work);
    Z.rad += mul_work;
    Z.rad.array() += detail::underflow_pad(k);
  };
  auto mul_enc = [&](const Factor& X, const Factor& Y) {
    MatrixEnclosure Z;
    mul_enc_into(X, Y, Z);
    return Z;
  };
  std::vector<Factor> chain;  // Φ(j δ), j = 0..kStride
  chain.push_back(factor({Eigen::MatrixXd::Identity(k, k), Eigen::MatrixXd::Zero(k, k)}));
  const Factor phi_delta = factor(ei.phi);
  for (int j = 1; j <= kStride; ++j) chain.push_back(factor(mul_enc(chain.back(), phi_delta)));
  const Factor phi_stride = factor(expm_enclosure(A, kStride * delta));
  Factor anchor = chain[0];

  const auto K_max = static_cast<std::size_t>(std::ceil(opt.horizon / delta - 1e-9));
  tube.times.reserve(std::min<std::size_t>(K_max + 1, 100000));
  tube.times.push_back(0.0);
  // Room for every sample up front: the loop below holds views into these blocks.
  const std::size_t capacity = std::min<std::size_t>(K_max + 1, 1000000);
  tube.phi_mid = PerSample<Eigen::MatrixXd>(k, k);
  tube.phi_rad = PerSample<Eigen::MatrixXd>(k, k);
  tube.v_center = PerSample<Eigen::VectorXd>(k, 1);
  tube.v_box = PerSample<Eigen::VectorXd>(k, 1);
  tube.phi_seg_extra = PerSample<Eigen::MatrixXd>(k, k);
  tube.v_seg_extra = PerSample<Eigen::VectorXd>(k, 1);
  for (auto* p : {&tube.phi_mid, &tube.phi_rad, &tube.phi_seg_extra}) p->reserve(capacity);
  for (auto* p : {&tube.v_center, &tube.v_box, &tube.v_seg_extra}) p->reserve(capacity);
  tube.phi_mid.push_back(chain[0].enc.mid);
  tube.phi_rad.push_back(chain[0].enc.rad);
  tube.v_center.push_back_zero();
  tube.v_box.push_back_zero();

  const double h0 = abs_hull(y0c, Y0G).maxCoeff();
  const double s0 = tube.S.size() ? tube.S.cwiseAbs().maxCoeff() : 0.0;
  int calm = 0;
  Eigen::VectorXd prev_hull = Eigen::VectorXd::Zero(k);
  // Workspace (no allocation inside the loop).
  Eigen::VectorXd vabs(k), box(k), vseg(k), nc(k);
  Eigen::MatrixXd pextra(k, k);
  MatrixEnclosure next_phi{Eigen::MatrixXd(k, k), Eigen::MatrixXd(k, k)};
  Eigen::MatrixXd abs_pk(k, k), rw_mm(k, k), rw_mr(k, k), rw_cd(k, k);
  Eigen::VectorXd rw_mc(k), rw_v(k), csum_abs(k);
  struct Run {
    std::size_t a, b;
    const InputStep* in;
  };
  std::vector<Run> runs;
  CumulativeSums sums(k);
  sums.reserve(std::min<std::size_t>(K_max + 2, 1000000));
  {
    const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(k, k);
    sums.push(zero, zero, zero);
  }
  Eigen::MatrixXd rw_nm(k, k), rw_nr(k, k), rw_na(k, k);
  for (std::size_t step = 0; step < K_max; ++step) {
    const double t0 = static_cast<double>(step) * delta;
    const double t1 = static_cast<double>(step + 1) * delta;
    // Φ_{step+1}: anchor × short chain (no long product chains: no wrapping of the radii).
    const int j = static_cast<int>((step + 1) % kStride);
    if (j == 0) {
      MatrixEnclosure next = mul_enc(anchor, phi_stride);
      const double tol = 1e-12 * (1.0 + next.mid.cwiseAbs().maxCoeff());
      if (next.rad.maxCoeff() > tol) next = expm_enclosure(A, t1);
      anchor = factor(std::move(next));
      tube.phi_mid.push_back(anchor.enc.mid);
      tube.phi_rad.push_back(anchor.enc.rad);
    } else {
      mul_enc_into(anchor, chain[static_cast<std::size_t>(j)], next_phi);
      tube.phi_mid.push_back(next_phi.mid);
      tube.phi_rad.push_back(next_phi.rad);
    }
    const ModeTube::PhiView Pk = tube.phi(step);
    const ModeTube::PhiView Pk1 = tube.phi(step + 1);
    const auto vc = tube.v_center[step];
    const InputStep* in = nullptr;
    if (!pieces.empty()) {
      const std::size_t q0 = piece_at(t0);
      std::size_t q1 = q0;
      while (q1 + 1 < pieces.size() && pieces[q1].until < t1) ++q1;
      in = &input_for(q0, q1);
    }
    {
      RoundUpward up;
      vabs = vc.cwiseAbs();
      if (step > 0) vabs += tube.v_box[step];  // V(t_0) = {0}
      vseg.noalias() = sf.D * vabs;  // Φ(τ) V_k ⊆ V_k ⊕ box(sup|Φ(τ) − I| |V_k|)
      if (in) vseg += in->seg;
      vseg *= (1.0 + 4.0 * gamma_n(k));
      abs_pk = Pk.mid.cwiseAbs() + Pk.rad;  // ≥ |Φ| over the enclosure
      small_product(abs_pk, sf.H, pextra);
      pextra += Pk.rad.cwiseMax(Pk1.rad);
    }
    // V(t_{N+1}) = Σ_{i≤N} Φ((N−i)δ) u_i, u_i ∈ U_i = V_δ(W on step i) ⊆ c + G β ⊕ box, without
    // wrapping: the steps are grouped in runs [a, b) with the same U (c, G, box). For a run,
    // Σ_i Φ_{N−i} u_i = (Σ_j Φ_j) c + Σ_j Φ_j (G β_j + e_j), j = N+1−b .. N−a; the first term
    // with the interval cumulative sums S_n = Σ_{l<n} Φ_l (S_{N+1−a} − S_{N+1−b}), the second
    // inside box((Σ_j |Φ_j|)(|G| 1 + box)) with the cumulative sums C_n ≥ Σ_{l<n} |Φ_l|. V is
    // never mapped by Φ again, so nothing is re-boxed per step (the recursion
    // V_{k+1} = reduce(Φ_δ V_k ⊕ U_k) wraps and grows for the stiff, non-normal helicopter
    // loops); this is the interval hull of the exact sum up to the rounding slack.
    {
      const ModeTube::PhiView& PN = Pk;
      const std::size_t last = sums.size() - 1;
      rw_nm = sums.mid(last) + PN.mid;
      {
        RoundUpward up;
        rw_nr = sums.rad(last) + PN.rad + rw_nm.cwiseAbs() * kUnitMargin();
        rw_na = sums.abs(last) + abs_pk;  // PN is Pk
      }
      sums.push(rw_nm, rw_nr, rw_na);
    }
    if (in) {
      if (runs.empty() || runs.back().in != in) runs.push_back({step, step + 1, in});
      else runs.back().b = step + 1;
    }
    const std::size_t N1 = step + 1;
    nc.setZero();
    box.setZero();
    {
      // Workspace (rw_*) allocated once; the products go straight into box (noalias).
      csum_abs.setZero();
      for (const auto& r : runs) {
        const std::size_t n1 = N1 - r.a, n2 = N1 - r.b;
        rw_mm = sums.mid(n1) - sums.mid(n2);
        rw_mc.noalias() = rw_mm * r.in->c;  // round to nearest: γ_k |Mm| |c| below covers it
        nc += rw_mc;
        RoundUpward up;
        rw_mr = sums.rad(n1) + sums.rad(n2) + (sums.mid(n1).cwiseAbs() + sums.mid(n2).cwiseAbs()) * kUnitMargin();
        // Σ_{l=n2}^{n1−1} |Φ_l| ≤ C_{n1} − C_{n2} + slack for the rounding of the partial sums
        const double slack = 4.0 * static_cast<double>(n1 + 1) * detail::kUnit + 1e-15;
        rw_cd = (sums.abs(n1) - sums.abs(n2)) + sums.abs(n1) * slack;
        box.noalias() += rw_mr * r.in->cabs;
        rw_v.noalias() = rw_mm.cwiseAbs() * r.in->cabs;
        box += rw_v * gamma_n(k);
        box.noalias() += rw_cd * r.in->gabs;
        csum_abs += nc.cwiseAbs() + rw_mc.cwiseAbs();
      }
      RoundUpward up;
      box += csum_abs * (2.0 * kUnitMargin());
      box.array() += detail::underflow_pad(k);
    }
    tube.phi_seg_extra.push_back(pextra);
    tube.v_seg_extra.push_back(vseg);
    tube.times.push_back(t1);
    tube.v_center.push_back(nc);
    tube.v_box.push_back(box);
    // Convergence (stopping rule).
    if (opt.stop_when_converged && (pieces.empty() || piece_at(t1) + 1 == pieces.size())) {
      const Eigen::MatrixXd absP = Pk1.mid.cwiseAbs() + Pk1.rad;
      const double hk = (absP * abs_hull(y0c, Y0G)).maxCoeff();
      const double sk = tube.S.size() ? (absP * tube.S.cwiseAbs()).maxCoeff() : 0.0;
      Eigen::VectorXd hull;
      {
        RoundUpward up;
        hull = tube.v_center.back().cwiseAbs() + tube.v_box.back();  // abs_hull of V(t_{N+1})
      }
      // "Stopped growing": no coordinate of the hull exceeds the running maximum by more than
      // the relative tolerance (order reduction makes the hull wobble; it may shrink).
      const double dv = (hull - prev_hull).cwiseMax(0.0).maxCoeff();
      const bool ok = hk <= opt.convergence_tolerance * std::max(h0, 1e-300) &&
                      sk <= opt.convergence_tolerance * std::max(s0, 1e-300) &&
                      dv <= opt.disturbance_tolerance * std::max(hull.maxCoeff(), 1e-300);
      prev_hull = prev_hull.cwiseMax(hull);
      calm = ok ? calm + 1 : 0;
      if (calm >= 10) {
        tube.converged = true;
        break;
      }
    }
  }
  for (auto* p : {&tube.phi_mid, &tube.phi_rad, &tube.phi_seg_extra}) p->release_unused();
  for (auto* p : {&tube.v_center, &tube.v_box, &tube.v_seg_extra}) p->release_unused();
  tube.cache = std::make_shared<detail::TubeCache>();
  return tube;
}

}  // namespace switchyard::reach
