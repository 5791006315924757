#pragma once
// Internal helpers of the reach module (not installed).

#include <cmath>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/reach/setpoint_mode.hpp>
#include <switchyard/sets.hpp>

namespace switchyard::reach::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kUnit = std::numeric_limits<double>::epsilon() * 0.5;
/// A generous relative rounding margin for one or two floating-point operations.
inline constexpr double kUnitMargin() { return 4.0 * kUnit; }

/// γ_n = n u / (1 − n u), rounded up generously: bound of the relative error of an n-term dot
/// product in round-to-nearest (Higham, Thm 3.5), with slack for the bound's own rounding.
inline double gamma_n(Eigen::Index n) { return 1.01 * static_cast<double>(n + 2) * kUnit / (1.0 - static_cast<double>(n + 2) * kUnit); }
/// A bound for underflow contributions in an n-term dot product.
inline double underflow_pad(Eigen::Index n) { return static_cast<double>(n + 1) * std::numeric_limits<double>::denorm_min() * 4.0; }

inline constexpr double kMaxMagnitude = kMaxModeMagnitude;
/// Throws std::invalid_argument when a finite number of the mode exceeds kMaxMagnitude.
void check_magnitudes(const SetpointMode& mode);

/// For each state coordinate: its position in `tracked` or −1.
std::vector<Eigen::Index> tracked_position(const SetpointMode& mode);

/// Whether the block bounds its local coordinate `local` (in some direction).
bool block_bounds(const ProductSet::Block& block, Eigen::Index local);

/// Human-readable name of state coordinate c of the mode.
std::string coord_name(const SetpointMode& mode, Eigen::Index c);

/// A closed half-space row over the tracked coordinates of a mode, with reference terms:
///   a · x_T + ar · r  <=  b   (strict when `strict`).
struct Row {
  Eigen::VectorXd a;   // k (tracked coordinates of the FROM mode)
  Eigen::VectorXd ar;  // m (reference of the set's own mode), may be empty
  double b = 0.0;
  bool strict = false;
};

/// A ball block over tracked coordinates (positions in the from mode's tracked list) that does
/// not move with the reference: tested per time by a sufficient test.
struct BallBlock {
  std::vector<Eigen::Index> pos;
  Eigen::VectorXd center;
  double radius = 0.0;
  bool strict = false;
};

/// The description of a target S_j(r_j) (or a constraint set) in the from mode's tracked
/// coordinates.
struct TargetRows {
  std::vector<Row> inner;  ///< inner approximation: all rows hold => inside
  std::vector<BallBlock> balls;  ///< additional per-time ball conditions (inner side)
  std::vector<Row> outer;  ///< outer approximation of the closure: one row violated => outside
  bool structural_fail = false;  ///< the set bounds a coordinate the from mode leaves free
  std::string structural_reason;
  bool unsupported = false;
  std::string unsupported_reason;
};

/// Rows of `set` ⊕ {shift · r} (shift n × m, or empty for a fixed set) over the tracked
/// coordinates of `from`. `ball_rows_for_moving`: inner polygon facets for 2-D balls.
TargetRows target_rows(const SetpointMode& from, const ProductSet& set, const Eigen::MatrixXd& shift,
                       const std::string& set_name, bool balls_may_be_time_only, int polygon_facets = 64);

}  // namespace switchyard::reach::detail
