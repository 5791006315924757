#pragma once
// The part of a mode's error that an added disturbance causes, bounded without wrapping, on the
// samples and segments of a tube of the mode without it (superposition; docs/modelling.md,
// "The remainder fixed point").
//
// For ė = A e + B w + G v the error is e(t) = e_base(t) + V(t) with e_base the error of
// ė = A e + B w (the base tube: same A, the mode's own disturbance) and
//     V(t) = ∫_0^t e^{A(t−s)} G v(s) ds,   |v_c(s)| ≤ w_{q,c} for s in piece q,
// by linearity. Two bounds on |V| (entrywise) avoid what a set recursion loses for stiff,
// non-normal A:
//   at the samples t_N = N δ, V(t_N) = Σ_{i<N} Φ((N−1−i)δ) ∫_0^δ e^{A(δ−s)} G v(iδ + s) ds, so
//       |V(t_N)| ≤ Σ_{i<N} |Φ_{N−1−i}| Gint w_i,   Gint ≥ ∫_0^δ |e^{As}| ds |G|,
//     with |Φ_j| from the base tube's sound enclosures of Φ(jδ) and w_i the largest |v| over the
//     pieces step i can meet; V is never re-mapped or reduced, so nothing wraps;
//   between samples, t = t_s + τ, τ ∈ [0, δ]: V(t) = Φ(τ) V(t_s) + ∫_0^τ e^{A(τ−s)} G v ds, so
//       |V(t)| ≤ |V(t_s)| + D |V(t_s)| + Gint w,   D ≥ sup_{τ≤δ} |Φ(τ) − I|,
//     where D and ∫_0^δ |e^{As}| ds come from `substeps` sub-steps σ = δ/substeps:
//       ∫_0^δ |e^{As}| ds ≤ Σ_{j<substeps} σ |Φ(jσ)| e^{|A|σ},   D = |A| ∫_0^δ |e^{As}| ds
//     (Φ(τ) − I = ∫_0^τ A e^{As} ds). With one sub-step this is the coarse e^{|A|δ} bound; for a
//     stiff loop (|A| δ > 1) it is several times the true sup, and fed back through a remainder
//     it can make a fixed point diverge.
// All sums and products are rounded upward with a relative slack; the bounds hold in exact
// arithmetic for every v as stated (any measurable v with those magnitudes).

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include <switchyard/reach/mode_tube.hpp>

namespace switchyard::model {

/// Entrywise bounds for one tube step δ: D ≥ sup_{τ≤δ} |e^{Aτ} − I|, Gint ≥ ∫_0^δ |e^{As}| ds |G|.
struct StepFactors {
  Eigen::MatrixXd D;     ///< k × k
  Eigen::MatrixXd Gint;  ///< k × p
};

/// Preconditions: A square and finite, G with A's rows, delta > 0, substeps >= 1
/// (std::invalid_argument otherwise).
StepFactors step_factors(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, double delta, int substeps);

/// |V| on a tube's grid for ė = A e + G v, v bounded per time piece.
class AddedDisturbance {
 public:
  /// `base`: the tube (uniform step `base.options.step`) whose Φ(t_k) enclosures are used; A
  /// the mode's error matrix (base's), G the added columns (k × p).
  AddedDisturbance(const reach::ModeTube& base, const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, int substeps);

  /// pad[s] ≥ |V(t)| entrywise for every t ∈ [t_s, t_{s+1}], s = 0 .. base.size() − 2, when
  /// |v_c(t)| ≤ wabs[q](c) on the piece q = [ends[q−1], ends[q]) (ends[−1] = 0; ends increasing,
  /// the last +infinity; wabs[q] >= 0, p entries).
  std::vector<Eigen::VectorXd> segment_radii(const std::vector<double>& ends, const std::vector<Eigen::VectorXd>& wabs) const;

  const StepFactors& factors() const { return factors_; }

 private:
  struct Run {  // steps [a, b) (step i covers [iδ, (i+1)δ]) meet the pieces whose largest |v| is w
    std::size_t a, b;
    Eigen::VectorXd w;
  };
  Eigen::VectorXd at_sample(std::size_t N, const std::vector<Run>& runs) const;
  std::vector<Run> step_runs(const std::vector<double>& ends, const std::vector<Eigen::VectorXd>& wabs) const;

  double delta_;
  std::vector<double> times_;
  StepFactors factors_;
  std::vector<Eigen::MatrixXd> cumulative_;  // C[j] ≥ Σ_{l<j} |Φ_l| Gint, j = 0 .. size − 1
};

}  // namespace switchyard::model
