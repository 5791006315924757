#pragma once
// The reach tube of one mode, computed once and reused for every reference and every target.
//
// Error coordinates e = x_T − x*_T(r) on the tracked coordinates T obey ė = A e + B w. With
// e(0) ∈ S_i(r) − x*(r) = (base − offset) + (shift − E) r, the tracked state is, for every
// x0 ∈ S_i(r), every admissible w and every r ∈ R_i,
//     x_T(t) ∈ Z(t) ⊕ {M(t) (r − r0)},   Z(t) = offset_T + E_T r0 + Φ(t) Y0 ⊕ V(t),
//     M(t) = E_T + Φ(t) S,   S = shift_T − E_T,
// with Φ(t) = e^{At}, r0 = reference_origin (the centre of R_i), Y0 an outer zonotope of
// base_T + S r0 − offset_T (the initial error set at r0) and V(t) the disturbance integral
// (time-varying pieces). Expanding about r0 rather than 0 keeps the part that moves with r
// small: Φ(t) enters both Z and M, and over a segment the two are enclosed independently,
// which costs |Φ(t) − Φ(t_k)| (|Y0| + |S| |r − r0|). Z does not depend on r: one tube per
// mode. The tube stores
// Φ(t_k) (interval), V(t_k) (a center and an axis box) and the bloating needed for a sound
// enclosure over every [t_k, t_{k+1}]; point_set / segment_set / point_map / segment_map
// assemble Z and M on demand. Over-approximation, sound in exact arithmetic (outward rounding
// where it matters; see docs/reach.md).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/expm.hpp>
#include <switchyard/reach/per_sample.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::reach {

struct TubeOptions {
  double step = 0.05;      ///< sample spacing δ (seconds)
  double horizon = 200.0;  ///< stop at this time at the latest
  int max_order = 10;      ///< generators ≤ max_order · k after reduction (every stored set)
  /// Stop before the horizon, in the last disturbance piece, once Φ(t) Y0 and Φ(t)(shift − E)
  /// are below convergence_tolerance (relative to their start) and the interval hull of V(t)
  /// changes by less than disturbance_tolerance (relative) per step, for 10 steps in a row.
  /// A heuristic: it only shortens the tube (later verdicts become Unknown), never unsound.
  bool stop_when_converged = true;
  double convergence_tolerance = 1e-6;
  double disturbance_tolerance = 1e-3;
  /// Outer approximation of 2-D balls of the initial set: a regular 2q-gon zonotope with q
  /// generators (circumradius / ball radius = 1 / cos(π / 2q)). Balls above 2-D: their box.
  int ball_generators = 8;
};

namespace detail {
struct TubeCache;  // per-target precomputations (pair tables), shared by copies of the tube
}

struct ModeTube {
  /// Sample times t_0 = 0 < t_1 < ... < t_K, δ apart (the last one may be the horizon).
  std::vector<double> times;
  bool converged = false;  ///< stopped by the convergence rule (not by the horizon)
  std::string initial_approximation;  ///< how S_i was over-approximated (outer, with the error)
  // x_T(t) ∈ point_set(k) ⊕ {point_map(k) (r − reference_origin)} at t_k, and the same with
  // segment_set / segment_map over [t_k, t_{k+1}].
  TubeOptions options;                ///< as computed

  // --- the representation (read through the accessors below) -------------------------------
  std::string mode_name;
  Eigen::Index k = 0;  ///< tracked dimension
  Eigen::Index m = 0;  ///< reference dimension
  std::vector<Eigen::Index> tracked;
  Eigen::VectorXd offset;       ///< offset_T (k), the equilibrium offset on the tracked coordinates
  Eigen::VectorXd reference_origin;   ///< r0 (m): maps act on r − r0
  Eigen::VectorXd center_offset;      ///< offset_T + E_T r0, rounded ...
  Eigen::VectorXd center_offset_err;  ///< ... with this elementwise error radius
  Eigen::MatrixXd E;            ///< E_T (k × m)
  Eigen::MatrixXd S;            ///< shift_T − E_T (k × m)
  Eigen::VectorXd y0_center;    ///< Y0 = (base_T − offset_T), outer zonotope
  Eigen::MatrixXd y0_generators;
  PerSample<Eigen::MatrixXd> phi_mid;   ///< Φ(t_k) ∈ phi_mid[k] ± phi_rad[k] (elementwise), k = 0..K
  PerSample<Eigen::MatrixXd> phi_rad;
  /// V(t_k) = v_center[k] ⊕ box(v_box[k]) (an axis box of radius v_box[k]); V(t_0) = {0} (no
  /// generators at t_0, and v_box[0] = 0).
  PerSample<Eigen::VectorXd> v_center;
  PerSample<Eigen::VectorXd> v_box;
  /// Segment k = [t_k, t_{k+1}]: Φ(t) ∈ (1−s)Φ_k + sΦ_{k+1} ± phi_seg_extra[k] for some s ∈ [0,1]
  /// (elementwise radius), and the disturbance part lies in V(t_k) ⊕ box(v_seg_extra[k]).
  PerSample<Eigen::MatrixXd> phi_seg_extra;
  PerSample<Eigen::VectorXd> v_seg_extra;
  /// Whether every disturbance piece contains 0 (w ≡ 0 is admissible: equilibria stay put).
  bool zero_disturbance_admissible = true;
  std::shared_ptr<detail::TubeCache> cache;

  std::size_t size() const { return times.size(); }
  /// Φ(t_k) as mid ± rad (views into the tube).
  struct PhiView {
    Eigen::Map<const Eigen::MatrixXd> mid, rad;
  };
  PhiView phi(std::size_t sample) const { return {phi_mid[sample], phi_rad[sample]}; }
  /// Drops the per-target precomputations cached in this tube (and its copies sharing them).
  void clear_cache();
  /// Z(t_k) in tracked state coordinates (closed zonotope; box part as axis generators).
  Zonotope point_set(std::size_t sample) const;
  /// M(t_k) as an interval matrix (k × m); it multiplies r − reference_origin.
  MatrixEnclosure point_map(std::size_t sample) const;
  /// Encloses Z(t) for every t ∈ [t_k, t_{k+1}] (sample < size() − 1).
  Zonotope segment_set(std::size_t sample) const;
  /// Encloses M(t) for every t ∈ [t_k, t_{k+1}].
  MatrixEnclosure segment_map(std::size_t sample) const;
  /// V(t_k): the disturbance part alone (the tube of the equilibrium, x*(r) ⊕ V).
  Zonotope disturbance_set(std::size_t sample) const;
};

/// Computes the tube. Preconditions: validate(mode) passes (it is called); options.step > 0,
/// horizon > 0, max_order ≥ 2 (std::invalid_argument otherwise). The initial base set must
/// be bounded on the tracked coordinates, its blocks Box, Ball or Zonotope.
ModeTube mode_tube(const SetpointMode& mode, const TubeOptions& options = {});

/// The tube of the same mode from another initial base set: Φ and the disturbance part do not
/// depend on it, only Y0 changes (with the tube's own options); a fresh cache. For a part of
/// S_i (the states not yet in a target). Preconditions: tube = mode_tube(mode, ...), base
/// n-dimensional, bounded on the tracked coordinates, blocks Box, Ball or Zonotope.
ModeTube with_initial_base(const ModeTube& tube, const SetpointMode& mode, const ProductSet& base);

}  // namespace switchyard::reach
