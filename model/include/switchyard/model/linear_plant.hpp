#pragma once
// A linear plant under state feedback, turned into a mode in one call.
//
// Plant ẋ = A x + B u + E w, w(t) ∈ W(t); controller u = u*(r) − K (x − x*(r)), with the
// equilibrium x*(r) = offset + map r of the mode and the feed-forward u*(r) = u0 + U r. On the
// tracked coordinates T the error e = x_T − x*_T(r) obeys
//     ė = (A − BK)_TT e + E_T w + c(r),   c(r) = A_T x*(r) + B_T u*(r),
// provided (A − BK)_TF = 0 (the tracked rows do not depend on the free coordinates F). c ≡ 0
// says that x*(r) is an equilibrium under u*(r). In double arithmetic A − BK and c are rounded;
// when either is not exact, what the rounding neglects (δ e + c(r), δ = exact − stored) is
// bounded soundly by the remainder fixed point and carried as extra disturbance columns.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <switchyard/model/plant_error.hpp>
#include <switchyard/model/remainder_fixed_point.hpp>
#include <switchyard/reach/hurwitz.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::model {

/// ẋ = A x + B u + E w. A is n × n, B n × m_u, E n × d (d = 0: no disturbance input; then
/// `disturbance` must be empty). `disturbance` holds pieces in R^d, as reach::ErrorDynamics
/// does (no pieces: w ≡ 0).
struct LinearPlant {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
  Eigen::MatrixXd E;
  std::vector<reach::DisturbancePiece> disturbance;
};

/// u*(r) = offset + map r: offset m_u numbers, map m_u × m.
struct FeedForward {
  Eigen::VectorXd offset;
  Eigen::MatrixXd map;
};

/// u = u*(r) − K (x − x*(r)), K m_u × n. Without a feed-forward, regulator_mode computes the
/// minimum-norm u*(r) with B_T u*(r) = −A_T x*(r) (least squares, then checked).
struct StateFeedback {
  Eigen::MatrixXd K;
  std::optional<FeedForward> feedforward;
};

struct LinearRegulator {
  reach::SetpointMode mode;       ///< ready for a library
  FeedForward feedforward;        ///< as given or computed
  Eigen::MatrixXd closed_loop;    ///< A − BK (n × n), rounded to nearest
  reach::HurwitzProof hurwitz;    ///< of (A − BK)_TT (proven, or regulator_mode throws)
  /// Bounds (0 when exact) of the entrywise rounding of (A − BK)_TT and of the equilibrium
  /// residual c(r) over R_i; a nonzero one is folded into the disturbance by `rounding`.
  double closed_loop_rounding = 0.0;
  double equilibrium_residual = 0.0;
  std::optional<RemainderBound> rounding;
  std::string report;  ///< what was computed, one line per fact
};

/// The mode of the plant under the gain. `sets` gives everything but the dynamics: name, state
/// names, R_i, the equilibrium map, tracked coordinates, S_i and X_i; its dynamics must be
/// empty (A with no entries). `rounding` is used only when A − BK or c(r) is inexact in double
/// (its tube horizon should cover the analysis horizon: the bound holds up to verified_until).
/// Throws PlantError naming the field: dimensions; non-finite entries; (A − BK)_TF ≠ 0;
/// (A − BK)_TT not proven Hurwitz (reach::prove_hurwitz); x*(r) not an equilibrium for any
/// feed-forward (relative residual above 1e-9); a rounding that cannot be bounded (R_i
/// unbounded where c(r) depends on r, or no fixed point); the assembled mode failing
/// reach::validate (field "mode").
LinearRegulator regulator_mode(const LinearPlant& plant, const StateFeedback& gain, const reach::SetpointMode& sets,
                               const FixedPointOptions& rounding = {});

}  // namespace switchyard::model
