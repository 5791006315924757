#pragma once
// The car of the second worked example (docs/modelling.md, "A worked example: a car"): a
// kinematic single-track model with quadratic aerodynamic drag and rolling resistance, and its
// tracking controller, both written once over a generic scalar S (double, model::ad::Dual,
// Interval), as model::nonlinear_regulator_mode expects.
//
// State x = [s, v, y, psi]: distance along the road (m), speed (m/s), lateral offset from the
// right lane's centre line (m, left positive), heading relative to the road (rad).
// Input u = [a, kappa]: traction acceleration (m/s^2) and path curvature (1/m, the steering).
//     s'   = v cos psi
//     v'   = a - c_d v^2 - c_r
//     y'   = v sin psi
//     psi' = v kappa
// plus an additive disturbance w = [w_v, w_y] on the rows of v (grade, head wind) and y
// (side wind, slip): see Disturbance.

#include <array>
#include <type_traits>

#include <Eigen/Core>

#include <switchyard/model/dual.hpp>

namespace switchyard::car {

inline constexpr int kStates = 4;      ///< s, v, y, psi
inline constexpr int kInputs = 2;      ///< a, kappa
inline constexpr int kReferences = 2;  ///< v_ref, y_ref

struct Parameters {
  double drag = 4.0e-4;    ///< c_d = rho C_d A / (2 m), 1/m (a 1500 kg car, C_d A = 1 m^2)
  double rolling = 0.15;   ///< c_r = g C_rr, m/s^2
};

/// Bounds of the additive disturbance: |w_v| <= speed, |w_y| <= lateral, for all time.
struct Disturbance {
  double speed = 0.1;     ///< m/s^2 on v'
  double lateral = 0.05;  ///< m/s on y'
};

/// ẋ = f(x, u) without the disturbance.
struct Plant {
  Parameters p;
  template <class S>
  std::array<S, kStates> operator()(const std::array<S, kStates>& x, const std::array<S, kInputs>& u) const {
    return {x[1] * model::ad::cos(x[3]), u[0] - p.drag * (x[1] * x[1]) - S(p.rolling), x[1] * model::ad::sin(x[3]),
            x[1] * u[1]};
  }
};

/// The tracking controller u = k(x, r), r = [v_ref, y_ref]: the feed-forward that holds
/// v = v_ref against drag and rolling resistance, and a state feedback on the error
/// e = [v - v_ref, y - y_ref, psi] (the gain K: 2 x 3, from model::lqr at the mode's centre).
struct Controller {
  Parameters p;
  Eigen::Matrix<double, 2, 3> K = Eigen::Matrix<double, 2, 3>::Zero();
  template <class S, class R>
  std::array<S, kInputs> operator()(const std::array<S, kStates>& x, const std::array<R, kReferences>& r) const {
    const S ev = x[1] - r[0], ey = x[2] - r[1];
    const S feed = p.drag * (r[0] * r[0]) + p.rolling;
    return {feed - (K(0, 0) * ev + K(0, 1) * ey + K(0, 2) * x[3]), S(0.0) - (K(1, 0) * ev + K(1, 1) * ey + K(1, 2) * x[3])};
  }
};

/// f(x, k(x, r)) + [0, w_v, w_y, 0] in double (the simulation's right-hand side).
inline std::array<double, kStates> closed_loop(const Plant& f, const Controller& k, const std::array<double, kStates>& x,
                                               const std::array<double, kReferences>& r, const std::array<double, 2>& w) {
  std::array<double, kStates> dx = f(x, k(x, r));
  dx[1] += w[0];
  dx[2] += w[1];
  return dx;
}

}  // namespace switchyard::car
