#pragma once
// The car's modes (docs/modelling.md, "A worked example: a car"): each a speed band and a lane,
// its LQR gain designed on the linearisation at the band's centre, and its SetpointMode from
// model::nonlinear_regulator_mode (sound remainder pieces), saved as a mode library.

#include <filesystem>
#include <string>
#include <vector>

#include <switchyard/car/plant.hpp>
#include <switchyard/graph/library.hpp>
#include <switchyard/model/lqr.hpp>
#include <switchyard/model/nonlinear_plant.hpp>

namespace switchyard::car {

/// What a mode is asked to do, in the user's terms.
struct ModeSpec {
  std::string name;
  std::string description;
  double speed_lower = 0, speed_upper = 0;  ///< R_i over v_ref (m/s)
  double lane_lower = 0, lane_upper = 0;    ///< R_i over y_ref (m)
  /// S_i(r), an open box over [v, y - y_ref, psi]: the speed part is fixed (it covers the speeds
  /// a mode is entered from, the same for every v_ref, so that R^ij is a product set), the
  /// lateral part moves with y_ref.
  Eigen::Vector3d initial_lower = Eigen::Vector3d::Zero(), initial_upper = Eigen::Vector3d::Zero();
  /// X_i (open box over v, y, psi; fixed, not moving with r).
  Eigen::Vector3d constraint_lower = Eigen::Vector3d::Zero(), constraint_upper = Eigen::Vector3d::Zero();
  /// LQR weights: Q = diag(1 / q^2) over [e_v, e_y, psi], R = diag(1 / r^2) over [a, kappa]
  /// (Bryson's rule: the largest acceptable error and input).
  Eigen::Vector3d error_scale = Eigen::Vector3d(1.0, 2.0, 0.2);
  Eigen::Vector2d input_scale = Eigen::Vector2d(1.0, 0.01);
};

/// The modes of the example: right and left lane at town speed (each also changes to its lane
/// from the other), a medium and a fast speed in the left lane (each entered from the speed
/// below), and the fast speed in the right lane (entered from the left lane).
std::vector<ModeSpec> mode_specs();

/// The fixed point's settings, and the library's analysis settings (the same tube).
model::FixedPointOptions fixed_point_options();

struct CarMode {
  ModeSpec spec;
  Controller controller;
  model::LqrResult lqr;
  model::NonlinearRegulator regulator;  ///< regulator.mode: the SetpointMode with the remainder
  double seconds = 0;                   ///< time to build
};

/// The SetpointMode of a spec without its dynamics (R_i, x*(r), tracked, S_i, X_i; B and W of
/// the additive disturbance).
reach::SetpointMode mode_sets(const ModeSpec& spec, const Disturbance& w = {});

/// The LQR design on the linearisation at (v0, y_ref, 0), v0 the band's centre.
model::LqrResult design_gain(const ModeSpec& spec, const Parameters& p = {});

/// Designs, linearises and bounds one mode; throws model::PlantError when its remainder has no
/// fixed point.
CarMode build_mode(const ModeSpec& spec, const Parameters& p = {}, const Disturbance& w = {});
std::vector<CarMode> build_modes(const Parameters& p = {}, const Disturbance& w = {});

graph::ModeLibrary car_library(const std::vector<CarMode>& modes);

/// apps/car/car.toml in the source tree.
std::filesystem::path default_library_path();

}  // namespace switchyard::car
