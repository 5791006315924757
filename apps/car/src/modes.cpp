#include <switchyard/car/modes.hpp>

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

namespace switchyard::car {

std::vector<ModeSpec> mode_specs() {
  // The road: two lanes 3.5 m wide, the right lane's centre at y = 0, edges at -1.75 and 5.25;
  // X_i keeps the car's centre 0.15 m inside them. Every mode's S_i is a box over the speed
  // (fixed: the speeds it is entered from) and the lateral errors about y_ref; a lane mode's box
  // reaches over the other lane so that it also performs the change.
  const Eigen::Vector3d road_lower(5.0, -1.6, -0.4), road_upper(30.0, 5.1, 0.4);
  std::vector<ModeSpec> specs;
  specs.push_back({"right", "town speed in the right lane (and the change to it from the left lane)", 12.5, 13.5, -0.1, 0.1,
                   Eigen::Vector3d(12.0, -0.6, -0.03), Eigen::Vector3d(14.0, 4.0, 0.03), road_lower, road_upper});
  specs.push_back({"left", "town speed in the left lane (and the change to it from the right lane)", 12.5, 13.5, 3.4, 3.6,
                   Eigen::Vector3d(12.0, -4.0, -0.03), Eigen::Vector3d(14.0, 0.6, 0.03), road_lower, road_upper});
  specs.push_back({"medium", "medium speed in the left lane, accelerating into it from town speed", 16.5, 17.5, 3.4, 3.6,
                   Eigen::Vector3d(12.0, -0.5, -0.02), Eigen::Vector3d(18.0, 0.5, 0.02), road_lower, road_upper});
  specs.push_back({"fast", "fast in the left lane (overtaking), accelerating into it from medium speed", 21.0, 23.0, 3.4, 3.6,
                   Eigen::Vector3d(16.0, -0.5, -0.02), Eigen::Vector3d(24.0, 0.5, 0.02), road_lower, road_upper});
  specs.push_back({"fast_right", "fast in the right lane (and the change to it from the left lane)", 21.0, 23.0, -0.1, 0.1,
                   Eigen::Vector3d(20.0, -0.5, -0.02), Eigen::Vector3d(24.0, 3.9, 0.02), road_lower, road_upper});
  // Above town speed a softer lateral weight (a slower lane change, smaller headings).
  for (auto& s : specs)
    if (s.speed_lower > 15.0) s.error_scale = Eigen::Vector3d(1.0, 4.0, 0.2);
  return specs;
}

model::FixedPointOptions fixed_point_options() {
  model::FixedPointOptions o;
  o.piece_ends = {0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0};
  o.tube.step = 0.02;
  o.tube.horizon = 30.0;
  return o;
}

reach::SetpointMode mode_sets(const ModeSpec& spec, const Disturbance& w) {
  reach::SetpointMode m{.name = spec.name,
                        .state_names = {"s", "v", "y", "psi"},
                        .references = Box(Eigen::Vector2d(spec.speed_lower, spec.lane_lower),
                                          Eigen::Vector2d(spec.speed_upper, spec.lane_upper)),
                        .equilibrium_offset = Eigen::VectorXd::Zero(kStates),
                        .equilibrium_map = Eigen::MatrixXd::Zero(kStates, kReferences),
                        .tracked = {1, 2, 3},
                        .dynamics = {},
                        .initial_base = ProductSet(kStates),
                        .initial_shift = Eigen::MatrixXd::Zero(kStates, kReferences),
                        .constraints = ProductSet(kStates)};
  m.equilibrium_map(1, 0) = 1.0;  // v* = v_ref
  m.equilibrium_map(2, 1) = 1.0;  // y* = y_ref; psi* = 0; s is free
  // The additive disturbance on the rows of v and y (tracked positions 0 and 1).
  m.dynamics.B = Eigen::MatrixXd::Zero(3, 2);
  m.dynamics.B(0, 0) = 1.0;
  m.dynamics.B(1, 1) = 1.0;
  m.dynamics.disturbance = {{std::numeric_limits<double>::infinity(),
                             Zonotope(Eigen::Vector2d::Zero(), Eigen::Vector2d(w.speed, w.lateral).asDiagonal())}};
  m.initial_base.add({1, 2, 3}, Box(spec.initial_lower, spec.initial_upper, Boundary::Open));
  m.initial_shift(2, 1) = 1.0;  // the lateral box moves with y_ref; the speed box is fixed
  m.constraints.add({1, 2, 3}, Box(spec.constraint_lower, spec.constraint_upper, Boundary::Open));
  return m;
}

model::LqrResult design_gain(const ModeSpec& spec, const Parameters& p) {
  // The linearisation over e = [e_v, e_y, psi] at v0: e_v' = -2 c_d v0 e_v + a,
  // e_y' = v0 psi, psi' = v0 kappa.
  const double v0 = 0.5 * (spec.speed_lower + spec.speed_upper);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  A(0, 0) = -2.0 * p.drag * v0;
  A(1, 2) = v0;
  Eigen::Matrix<double, 3, 2> B = Eigen::Matrix<double, 3, 2>::Zero();
  B(0, 0) = 1.0;
  B(2, 1) = v0;
  const Eigen::Matrix3d Q = spec.error_scale.cwiseInverse().cwiseAbs2().asDiagonal();
  const Eigen::Matrix2d R = spec.input_scale.cwiseInverse().cwiseAbs2().asDiagonal();
  return model::lqr(A, B, Q, R);
}

CarMode build_mode(const ModeSpec& spec, const Parameters& p, const Disturbance& w) {
  const auto t0 = std::chrono::steady_clock::now();
  Controller controller{p, Eigen::Matrix<double, 2, 3>::Zero()};
  model::LqrResult gain = design_gain(spec, p);
  controller.K = gain.K;
  model::NonlinearRegulator reg = model::nonlinear_regulator_mode<kStates, kInputs, kReferences>(
      Plant{p}, controller, mode_sets(spec, w), fixed_point_options());
  CarMode cm{spec, controller, std::move(gain), std::move(reg), 0.0};
  cm.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return cm;
}

std::vector<CarMode> build_modes(const Parameters& p, const Disturbance& w) {
  std::vector<CarMode> out;
  for (const ModeSpec& s : mode_specs()) out.push_back(build_mode(s, p, w));
  return out;
}

graph::ModeLibrary car_library(const std::vector<CarMode>& modes) {
  graph::ModeLibrary lib;
  lib.name = "car";
  lib.description =
      "A car on a two-lane road (docs/modelling.md, the second worked example): kinematic single-track model "
      "with quadratic drag, state [s, v, y, psi], input [a, kappa], under LQR tracking controllers of a speed "
      "and a lane. Each mode from model::nonlinear_regulator_mode: the closed-loop Jacobian at the band's "
      "centre, an additive disturbance on v and y, and the linearisation remainder bounded soundly per time "
      "piece. Generated by switchyard_car_tool write-library.";
  lib.states = {"s", "v", "y", "psi"};
  for (const CarMode& m : modes) lib.modes.push_back(m.regulator.mode);
  lib.analysis.tube = fixed_point_options().tube;
  return lib;
}

std::filesystem::path default_library_path() { return std::filesystem::path(SWITCHYARD_CAR_SOURCE_DIR) / "car.toml"; }

}  // namespace switchyard::car
