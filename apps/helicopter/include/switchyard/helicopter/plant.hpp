#pragma once
// The planar helicopter of eq. (2.3)-(2.4), with the dynamic extension of Section 5:
// the rotor thrust T_M and the longitudinal tilt path angle a_M are states, driven by the
// controller through their rates u = [Ṫ_M, ȧ_M].
//
//   ṗ_x = v_x                         v̇_x = -(T_M/m) sin(θ + a_M)
//   ṗ_z = v_z                         v̇_z = g - (T_M/m) cos(θ + a_M)        (z down)
//   θ̇   = θ̇                           θ̈   = (M_M a_M + h_M T_M sin a_M) / I_y
//   Ṫ_M = u_T                         ȧ_M = u_a
//
// (2.3) written out: [cos θ, sin θ; -sin θ, cos θ] [-T sin a; -T cos a] / m
//   = -(T/m) [sin(θ + a); cos(θ + a)].

#include <array>

#include <switchyard/helicopter/dual.hpp>
#include <switchyard/helicopter/parameters.hpp>

namespace switchyard::helicopter {

template <class S>
using State = std::array<S, kStateDim>;

/// ẋ_ex for the rates u_T = Ṫ_M and u_a = ȧ_M. S is double, Interval or an ad::Dual of them.
template <class S>
State<S> plant(const State<S>& x, const S& u_T, const S& u_a, const Parameters& p) {
  const S phi = x[THETA] + x[TILT];
  const S thrust_per_mass = x[THRUST] / p.m;
  State<S> dx;
  dx[PX] = x[VX];
  dx[VX] = -(thrust_per_mass * ad::sin(phi));
  dx[PZ] = x[VZ];
  dx[VZ] = p.g - thrust_per_mass * ad::cos(phi);
  dx[THETA] = x[OMEGA];
  dx[OMEGA] = (p.M_M * x[TILT] + p.h_M * (x[THRUST] * ad::sin(x[TILT]))) / p.I_y;
  dx[THRUST] = u_T;
  dx[TILT] = u_a;
  return dx;
}

/// The original 6-state model (2.3)-(2.4) with u = [T_M, a_M] as inputs: [ṗ_x, v̇_x, ṗ_z, v̇_z, θ̇, θ̈].
inline std::array<double, 6> plant6(const std::array<double, 6>& x, double T_M, double a_M,
                                    const Parameters& p) {
  const double c = std::cos(x[4]);
  const double s = std::sin(x[4]);
  const double fx = -T_M * std::sin(a_M);
  const double fz = -T_M * std::cos(a_M);
  return {x[1], (c * fx + s * fz) / p.m, x[3], (-s * fx + c * fz) / p.m + p.g, x[5],
          (p.M_M * a_M + p.h_M * T_M * std::sin(a_M)) / p.I_y};
}

}  // namespace switchyard::helicopter
