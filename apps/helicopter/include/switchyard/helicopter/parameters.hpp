#pragma once
// Physical parameters of the planar helicopter of eq. (2.3)-(2.4) and the layout of the
// extended state x_ex = [p_x, v_x, p_z, v_z, θ, θ̇, T_M, a_M] (Section 5 of the paper).
//
// The paper gives no numbers. These are the values of the helicopter demo of Ptolemy II
// (model by J. Liu and T. J. Koo), SI units; z points down, so hover thrust is T_M = m g.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace switchyard::helicopter {

struct Parameters {
  double m = 4.9;          ///< mass [kg]
  double I_y = 0.271256;   ///< pitch moment of inertia [kg m²]
  double h_M = 0.2943;     ///< main rotor hub height above the centre of gravity [m]
  double M_M = 25.23;      ///< rotor flapping moment coefficient [N m / rad]
  double g = 9.8;          ///< gravity [m / s²]

  double hover_thrust() const { return m * g; }
  /// ∂θ̈/∂a_M at hover trim: (M_M + h_M m g) / I_y ≈ 145.1 s⁻².
  double pitch_gain() const { return (M_M + h_M * m * g) / I_y; }
};

/// Indices of the extended state.
enum StateIndex : Eigen::Index { PX = 0, VX = 1, PZ = 2, VZ = 3, THETA = 4, OMEGA = 5, THRUST = 6, TILT = 7 };
inline constexpr Eigen::Index kStateDim = 8;

inline std::vector<std::string> state_names() {
  return {"p_x", "v_x", "p_z", "v_z", "theta", "theta_dot", "T_M", "a_M"};
}

}  // namespace switchyard::helicopter
