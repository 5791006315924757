#pragma once
// The parts of a mode other than its dynamics, as Python gives them: shared by SetpointMode(...)
// (library.cpp) and regulator_mode(...) (model.cpp), which computes the dynamics from a plant.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include <switchyard/reach/setpoint_mode.hpp>

namespace switchyard::python {

/// A mode's name, states, R_i, x*(r), tracked coordinates (names or indices), S_i (at r = 0)
/// and how it moves with r ("equilibrium", "fixed" or an n x m array), X_i (None: unconstrained).
struct ModeSets {
  std::string name;
  std::vector<std::string> states;
  Box references;
  Eigen::MatrixXd equilibrium_map;
  std::vector<std::variant<Eigen::Index, std::string>> tracked;
  ProductSet initial;
  pybind11::object initial_shift;
  std::optional<ProductSet> constraints;
  std::optional<Eigen::VectorXd> equilibrium_offset;
};

/// The mode with empty dynamics, not yet validated (reach::validate needs the dynamics).
/// Throws std::invalid_argument for a tracked name that is not a state or a bad initial_shift.
reach::SetpointMode mode_sets(ModeSets fields);

/// None; one Box or Zonotope (for all time); or [(until, set), ...] in order of until.
std::vector<reach::DisturbancePiece> disturbance_pieces(const pybind11::object& given);

}  // namespace switchyard::python
