#pragma once
// A sound piecewise-in-time bound on a remainder g(e) that the linear error dynamics of a mode
// neglect, found as a fixed point of "remainder over the regions the tube visits" and "tube with
// that remainder as a disturbance" (docs/modelling.md, "The remainder fixed point").
//
// The true error obeys ė = A e + B w + G g(e) (G: unit columns on the remainder rows). Given
// regions Ω_q (boxes over the tracked errors), one per time piece [t_{q-1}, t_q), put
// W_q = enclosure of g(Ω_q) and compute the tube of ė = A e + B w + G v, v(t) ∈ W_q. If on every
// segment of piece q the tube's error hull lies strictly inside Ω_q, then every true trajectory
// stays in the tube up to the tube's last sample: until it leaves some Ω_q it is a trajectory of
// the disturbed linear system, hence in the tube, hence strictly inside Ω_q, so by continuity it
// never leaves. The bound is proven on [0, verified_until] (the tube's last sample): an analysis
// must not use the mode beyond that time (the verification tube runs to the library's horizon).
//
// The "tube with that remainder" may be any sound enclosure of the disturbed linear system; two
// are offered (FixedPointOptions::verification). Reach: reach::mode_tube of the mode with the
// pieces. Superposed: by linearity e(t) = e_base(t) + V(t), e_base in the tube of `base` (the
// mode's own disturbance included, computed once) and V(t) = ∫ e^{A(t−s)} G v(s) ds bounded
// entrywise without wrapping (added_disturbance.hpp), so each segment's hull is base's error hull
// widened by ±|V|. Either way the mode returned carries the pieces as a disturbance, and the
// analysis's own tube of it is sound by itself.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets/interval.hpp>

namespace switchyard::model {

/// An enclosure of the remainder g over a region: `region` holds one interval per tracked
/// coordinate (errors, in the order of mode.tracked); the result one interval per remainder row,
/// sound in exact arithmetic (outward rounding). Must not throw for bounded regions.
using RemainderFunction = std::function<IntervalVector(const IntervalVector& region)>;

struct FixedPointOptions {
  /// Ends of the time pieces (seconds, finite, > 0, increasing); a last piece to +infinity is
  /// added. Empty: one piece for all time.
  std::vector<double> piece_ends;
  /// Each region is the interval hull of the tube on its piece, widened by this fraction of its
  /// radius (plus 1e-9), so that the next tube can fit strictly inside.
  double inflation = 0.1;
  int max_iterations = 30;
  /// The verification tube; stop_when_converged is ignored (the tube runs to the horizon).
  reach::TubeOptions tube;
  /// An error bound above this in absolute value stops the iteration as diverged.
  double divergence_limit = 1e6;
  /// How each iteration encloses the errors under the remainder (both sound; see below):
  /// Reach: reach::mode_tube of the mode with the remainder pieces, the tube the analysis uses.
  /// Superposed: the tube of `base` (its own disturbance included) is computed once, and the
  /// remainder's part of the error is added as the entrywise bound of added_disturbance.hpp:
  /// per step the integral of |e^{As}| times the largest |g| the step can meet, summed over the
  /// steps with the base tube's |Φ(jδ)|, never re-mapped (no wrapping). It treats every
  /// remainder interval as symmetric about 0 (its largest |g|), which reach's tube does not, but
  /// it avoids reach's per-step allowance for a time-varying disturbance (about 2 sup|Φ(τ) − I| δ |g|),
  /// which for a stiff loop (|A| δ near 1 and above) is of the size of the step's integral
  /// itself. Precondition: none beyond base's (superposition holds for every linear A).
  enum class Verification { Reach, Superposed };
  Verification verification = Verification::Reach;
  /// Superposed only: sub-steps per tube step for the inter-sample bound
  /// sup_{τ≤δ} |e^{Aτ} − I| ≤ |A| Σ_j σ |e^{A jσ}| e^{|A|σ}, σ = δ / inter_sample_substeps
  /// (1: the coarse e^{|A|δ} − I bound, which is several times the true sup for a stiff loop).
  int inter_sample_substeps = 16;
};

struct RemainderBound {
  /// The mode with the remainder as extra disturbance columns (unit columns on `rows`) and the
  /// pieces merged with the mode's own disturbance pieces (block-diagonal zonotopes).
  reach::SetpointMode mode;
  bool proven = false;                  ///< the fixed point was reached (see the header comment)
  int iterations = 0;
  std::vector<Eigen::Index> rows;       ///< positions in mode.tracked of the remainder columns
  std::vector<double> piece_ends;       ///< as used, the last one +infinity
  std::vector<IntervalVector> regions;  ///< Ω_q over the tracked errors
  std::vector<IntervalVector> remainders;  ///< g(Ω_q) over `rows`
  double verified_until = 0.0;          ///< the bound holds on [0, verified_until] seconds
  std::string report;                   ///< what was proven, or what grew and where
};

/// Runs the fixed point from the tube of `base` without the remainder. Never throws for a failed
/// fixed point: proven = false with the reason in `report` (the returned mode then carries the
/// last pieces tried, which are NOT a proven bound). Throws std::invalid_argument when base fails
/// reach::validate, rows are not distinct positions in [0, k), the options are out of range, or
/// the regions are unbounded (error_hull).
RemainderBound bound_remainder(const reach::SetpointMode& base, const std::vector<Eigen::Index>& rows,
                               const RemainderFunction& remainder, const FixedPointOptions& options = {});

/// The mode `base` with extra disturbance columns: B' = [B, G] (G: unit columns on `rows`,
/// positions in mode.tracked) and pieces W'(t) = W(t) × box(extra(t)), the piece ends the union
/// of both. extra[q] covers [ends[q-1], ends[q]); ends.back() is +infinity.
reach::SetpointMode with_extra_disturbance(const reach::SetpointMode& base, const std::vector<Eigen::Index>& rows,
                                           const std::vector<double>& ends, const std::vector<IntervalVector>& extra);

}  // namespace switchyard::model
