#pragma once
// The four control modes of Example 1 / Example 2 as reach::SetpointMode objects, with the
// paper's sets (PAPER-NOTES.md) and a sound disturbance bound for what the linearisation
// neglects: each mode is model::nonlinear_regulator_mode of the plant (2.3)-(2.4) under the
// mode's linear law (Controller::input), the remainder fixed point the model API's
// (docs/helicopter.md, "The remainder bound").

#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/helicopter/controller.hpp>
#include <switchyard/model/error_hull.hpp>
#include <switchyard/model/remainder_fixed_point.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets/interval.hpp>

namespace switchyard::helicopter {

/// The paper's numbers (Section 5), one place. Velocities in m/s, angles in rad.
struct PaperSets {
  double hover_ball = 4.0;    ///< ε_1x = ε_1z: S_1 = B([r_1x, 0], 4) × B([r_1z, 0], 4) × S_in
  double inner_ball = 0.2;    ///< S_in = B(0, 0.2) over [θ, θ̇, T_M - m g, a_M]
  double v_lo = -6, v_hi = 6;           ///< v_x, v_z bounds of X_1, X_2 (and the free sides of X_3, X_4)
  double v_cruise_lo = 1;               ///< v_x lower bound of X_3, X_4
  double v_ascend_hi = 1;               ///< v_z upper bound of X_3
  double v_descend_lo = -1;             ///< v_z lower bound of X_4
};

/// Settings of the remainder fixed point.
struct RemainderOptions {
  /// Ends of the disturbance pieces (seconds, increasing); a last piece to +infinity is added.
  /// Default: 0.05 s pieces for the first second, 0.25 s to 5 s, 1 s to 20 s, then coarser.
  std::vector<double> piece_ends;
  /// Each region Ω_k is the interval hull of the tube on piece k, widened by this fraction of
  /// its radius (plus 1e-9) so that the next tube can fit strictly inside.
  double inflation = 0.1;
  int max_iterations = 40;
  /// The tube used to verify the fixed point (run to the horizon without early stop). The
  /// stiff inner loop (|A| up to ~180 s⁻¹) needs a short step for tight segment enclosures.
  reach::TubeOptions tube = default_tube();

  static reach::TubeOptions default_tube() {
    reach::TubeOptions t;
    t.step = 0.01;
    t.horizon = 100.0;
    return t;
  }

  static std::vector<double> default_piece_ends();

  /// The model API's options: these, with the Superposed verification (the base tube plus the
  /// remainder's part bounded without wrapping, 16 inter-sample sub-steps) that the stiff inner
  /// loop needs (reach's tube of the mode with the pieces is 0.16-0.21 % looser here).
  model::FixedPointOptions fixed_point() const;
};

/// One mode with the evidence for its disturbance bound.
struct HelicopterMode {
  ModeKind kind = ModeKind::Hover;
  Controller controller;
  reach::SetpointMode mode{.name = {}, .state_names = {}, .references = Box::unbounded(1), .equilibrium_offset = {},
                           .equilibrium_map = {}, .tracked = {}, .dynamics = {}, .initial_base = ProductSet(1),
                           .initial_shift = {}, .constraints = ProductSet(1)};
  std::vector<Eigen::Index> remainder_rows;  ///< state coordinates with a remainder (B's columns)
  std::vector<double> piece_ends;            ///< piece k covers [piece_ends[k-1], piece_ends[k])
  std::vector<IntervalVector> regions;       ///< Ω_k over the tracked coordinates (errors)
  std::vector<IntervalVector> remainders;    ///< g(Ω_k) over remainder_rows
  bool fixed_point = false;  ///< the final tube lies strictly inside every Ω_k it visits
  /// The model API proved the closed loop translation-invariant in r (∂_r F_T exactly 0): the
  /// remainder does not depend on the reference, which is what admits hover's R_1 = R².
  bool translation_invariant = false;
  int iterations = 0;
  double verified_until = 0;  ///< the tube's last time: the bound is proven on [0, verified_until]
  reach::ModeTube tube;       ///< the tube computed with the final pieces
  std::string report;         ///< one paragraph: what was proven, or why the iteration failed
};

/// The SetpointMode of one mode with the paper's sets and no disturbance yet.
reach::SetpointMode paper_mode_without_remainder(ModeKind kind, const Controller& c, const PaperSets& sets = {});

/// Builds the mode and its remainder bound through model::nonlinear_regulator_mode. Never throws
/// for a failed fixed point: it returns fixed_point = false with the reason in report (the mode
/// then has no remainder pieces: it is NOT a sound model of the plant).
HelicopterMode build_mode(ModeKind kind, const Design& design = {}, const RemainderOptions& options = {},
                          const PaperSets& sets = {}, const Parameters& params = {});

/// All four, in the order hover, cruise, ascend, descend (in parallel).
std::vector<HelicopterMode> build_modes(const Design& design = {}, const RemainderOptions& options = {},
                                        const PaperSets& sets = {}, const Parameters& params = {});

/// Interval hull of the errors e = x_T - x*_T(r) on segment k of the tube, over every r in
/// the mode's reference box (tracked coordinates): the model module's.
using model::error_hull;

}  // namespace switchyard::helicopter
