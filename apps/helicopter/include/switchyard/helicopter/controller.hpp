#pragma once
// The four mode controllers (Section 5 of the paper): setpoint regulators built as outer x/z
// loops acting through an inner thrust/attitude loop, with the dynamic extension that makes
// x_ex = [p_x, v_x, p_z, v_z, θ, θ̇, T_M, a_M] the closed-loop state.
//
// Design (approximate linearisation about hover trim, cf. Koo & Sastry CDC 1998, the paper's
// reference [2]): about trim (θ = θ̇ = a_M = 0, T_M = m g) the extended plant splits into
//   x-chain  [p_x, v_x, θ, θ̇, a_M], input ȧ_M:  v̇_x = -g(θ + a_M), θ̈ = b a_M (b = pitch_gain()),
//   z-chain  [p_z, v_z, T_M - m g],  input Ṫ_M:  v̇_z = -(T_M - m g)/m,
// both controllable. The gains place the closed-loop poles of each chain: slow outer poles
// (the position loop of hover, the velocity loop of cruise/ascend/descend) and fast inner
// poles (pitch attitude, rotor tilt, thrust). The control law is linear in the state,
//   u = [Ṫ_M, ȧ_M] = -K (x - x*(r)),
// so every nonlinearity of the closed loop is the plant's own (v̇_x, v̇_z, θ̈ rows); the model
// API bounds it (modes.hpp, model::nonlinear_regulator_mode). The design is in docs/helicopter.md.

#include <array>
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <switchyard/helicopter/plant.hpp>

namespace switchyard::helicopter {

enum class ModeKind { Hover, Cruise, Ascend, Descend };

/// "hover", "cruise", "ascend", "descend".
std::string mode_name(ModeKind kind);
/// The paper's label: q1 .. q4.
std::string mode_label(ModeKind kind);
inline constexpr std::array<ModeKind, 4> kAllModes = {ModeKind::Hover, ModeKind::Cruise, ModeKind::Ascend,
                                                      ModeKind::Descend};
/// Hover regulates position (r = [r_x, r_z]); the other three regulate velocity (r = [r_vx, r_vz]).
inline bool tracks_position(ModeKind kind) { return kind == ModeKind::Hover; }

/// Closed-loop pole locations (all real parts negative), shared by the x and z loops.
struct Design {
  /// Hover position loop: a pair with natural frequency hover_omega [rad/s], damping hover_zeta.
  double hover_omega = 0.25;
  double hover_zeta = 0.9;
  /// Cruise / ascend / descend velocity loop: one real pole at -velocity_rate [1/s].
  double velocity_rate = 0.3;
  /// Inner attitude loop (θ, θ̇, a_M) of hover and cruise: three real poles at -pitch_rates[k] [1/s].
  std::array<double, 3> pitch_rates = {8.0, 10.0, 12.0};
  /// The same loop for ascend and descend. Faster, because X_3 and X_4 keep only 0.5 m/s of v_x
  /// below S_3 and S_4 (v_x > 1 against v_x > 1.5): the attitude error that S_in allows tilts
  /// the thrust and brakes v_x until this loop removes it. Sampled on the nonlinear plant from
  /// v_x = 1.5 and the worst direction of S_in, v_x dips to 0.97 (r_x = 2) .. 1.08 (r_x = 4)
  /// with 8-12 s⁻¹, which leaves nothing for the tube's over-approximation, and to 1.26 .. 1.34
  /// with 16-24 s⁻¹. Hover and cruise keep the slower loop: their X_i leave 2.5 m/s, and at
  /// 16-24 s⁻¹ their remainder iteration diverges (docs/helicopter.md).
  std::array<double, 3> climb_pitch_rates = {16.0, 20.0, 24.0};
  /// The attitude poles of the mode `kind` (pitch_rates or climb_pitch_rates).
  const std::array<double, 3>& attitude_rates(ModeKind kind) const {
    return kind == ModeKind::Ascend || kind == ModeKind::Descend ? climb_pitch_rates : pitch_rates;
  }
  /// Thrust loop: one real pole at -thrust_rate [1/s].
  double thrust_rate = 10.0;
};

/// A mode's controller: u = [Ṫ_M, ȧ_M] = -K (x - x*(r)), K is 2 × 8 (rows u_T, u_a).
struct Controller {
  ModeKind kind = ModeKind::Hover;
  Parameters params;
  Design design;
  Eigen::Matrix<double, 2, kStateDim> K = Eigen::Matrix<double, 2, kStateDim>::Zero();

  /// The equilibrium x*(r) (positions 0 for the velocity modes, where they are free).
  Eigen::Matrix<double, kStateDim, 1> equilibrium(const std::array<double, 2>& r) const;

  /// The control law u = [u_T, u_a] = −K (x − x*(r)), for any scalar type of the state and of
  /// the reference (the model API differentiates it in both). Coordinates with no gain (the
  /// free positions of the velocity modes) do not enter at all.
  template <class S, class R>
  std::array<S, 2> input(const State<S>& x, const std::array<R, 2>& r) const {
    const Eigen::Matrix<double, kStateDim, 1> off = equilibrium({0.0, 0.0});
    const Eigen::Index ref0 = tracks_position(kind) ? PX : VX, ref1 = tracks_position(kind) ? PZ : VZ;
    S u_T(0.0);
    S u_a(0.0);
    for (Eigen::Index j = 0; j < kStateDim; ++j) {
      if (K(0, j) == 0.0 && K(1, j) == 0.0) continue;
      const std::size_t sj = static_cast<std::size_t>(j);
      S xs = S(off(j));  // x*(r)_j = off_j (+ r_l on the coordinate the reference sets)
      if (j == ref0) xs = xs + r[0];
      if (j == ref1) xs = xs + r[1];
      const S d = x[sj] - xs;
      if (K(0, j) != 0.0) u_T = u_T - K(0, j) * d;
      if (K(1, j) != 0.0) u_a = u_a - K(1, j) * d;
    }
    return {u_T, u_a};
  }

  /// ẋ of the closed loop for the constant reference r.
  template <class S>
  State<S> closed_loop(const State<S>& x, const std::array<double, 2>& r) const {
    const std::array<S, 2> u = input(x, r);
    return plant(x, u[0], u[1], params);
  }

  /// The same in error coordinates e = x - x*(r), evaluated at r = 0. On the tracked
  /// coordinates (all for hover; all but p_x, p_z otherwise) it is independent of r: the
  /// plant does not depend on positions or velocities.
  template <class S>
  State<S> error_dynamics(const State<S>& e) const {
    const Eigen::Matrix<double, kStateDim, 1> xs = equilibrium({0.0, 0.0});
    State<S> x;
    for (std::size_t j = 0; j < kStateDim; ++j) x[j] = e[j] + xs(static_cast<Eigen::Index>(j));
    return closed_loop(x, {0.0, 0.0});
  }
};

/// Places the poles of `design` for the mode `kind` (Ackermann's formula on each chain).
Controller make_controller(ModeKind kind, const Design& design = {}, const Parameters& params = {});

/// Closed-loop poles of the design for the mode, as placed (x-chain then z-chain).
std::vector<std::complex<double>> design_poles(ModeKind kind, const Design& design);

/// Jacobian of the closed loop at the equilibrium (8 × 8), by forward-mode AD.
Eigen::Matrix<double, kStateDim, kStateDim> linearisation(const Controller& c);

}  // namespace switchyard::helicopter
