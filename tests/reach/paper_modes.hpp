#pragma once
// Four modes shaped like the paper's helicopter example (Section 5 table), with simple
// stable error dynamics: state x = [p_x, v_x, p_z, v_z, θ, θ̇, T, a] (deviations for the inner
// states). Hover tracks all 8 coordinates with a ball initial set moving with r; cruise,
// ascend and descend track velocities and inner states with fixed initial boxes.
#include <numbers>

#include "helpers.hpp"

namespace reach_test {

inline Eigen::MatrixXd inner_A() {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A << -3, 1, 0, 0,  //
      0, -4, 0.5, 0,  //
      0, 0, -5, 1,  //
      0, 0, 0, -6;
  return A;
}

inline ProductSet paper_constraints(double vxlo, double vxhi, double vzlo, double vzhi) {
  const double inf = std::numeric_limits<double>::infinity();
  ProductSet X(8);
  X.add({1}, Box(vec({vxlo}), vec({vxhi}), Boundary::Open));
  X.add({3}, Box(vec({vzlo}), vec({vzhi}), Boundary::Open));
  X.add({4}, Box(vec({-std::numbers::pi / 2}), vec({std::numbers::pi / 2}), Boundary::Open));
  (void)inf;
  return X;
}

inline std::vector<DisturbancePiece> paper_disturbance(Eigen::Index p, double early, double late) {
  const double inf = std::numeric_limits<double>::infinity();
  return {DisturbancePiece{5.0, Zonotope(Eigen::VectorXd::Zero(p), early * Eigen::MatrixXd::Identity(p, p))},
          DisturbancePiece{inf, Zonotope(Eigen::VectorXd::Zero(p), late * Eigen::MatrixXd::Identity(p, p))}};
}

inline SetpointMode hover(double w_early = 0.02, double w_late = 0.005) {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(8, 8);
  A.block(0, 0, 2, 2) << 0, 1, -1, -2;
  A.block(2, 2, 2, 2) << 0, 1, -1, -2;
  A.block(4, 4, 4, 4) = inner_A();
  A(1, 4) = 0.1;  // the pitch drives the longitudinal acceleration
  A(3, 6) = 0.1;  // the thrust deviation drives the vertical one
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(8, 2);
  B(1, 0) = 1;
  B(3, 1) = 1;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(8, 2);
  E(0, 0) = 1;
  E(2, 1) = 1;
  SetpointMode m{.name = "hover",
                 .state_names = {"p_x", "v_x", "p_z", "v_z", "theta", "theta_dot", "T", "a"},
                 .references = Box(vec({-inf, -inf}), vec({inf, inf})),
                 .equilibrium_offset = Eigen::VectorXd::Zero(8),
                 .equilibrium_map = E,
                 .tracked = {0, 1, 2, 3, 4, 5, 6, 7},
                 .dynamics = {A, B, paper_disturbance(2, w_early, w_late)},
                 .initial_base = ProductSet(8),
                 .initial_shift = E,
                 .constraints = paper_constraints(-6, 6, -6, 6)};
  m.initial_base.add({0, 1}, Ball(vec({0, 0}), 4.0, Boundary::Open));
  m.initial_base.add({2, 3}, Ball(vec({0, 0}), 4.0, Boundary::Open));
  m.initial_base.add({4, 5, 6, 7}, Ball(Eigen::VectorXd::Zero(4), 0.2, Boundary::Open));
  return m;
}

/// Velocity-tracking mode: references r = (v_x, v_z) in refs; initial set fixed:
/// v_x ∈ (sx0, sx1), v_z ∈ (sz0, sz1), inner ball; positions free.
inline SetpointMode velocity_mode(const char* name, Box refs, double sx0, double sx1, double sz0, double sz1,
                                  ProductSet X, double w_early = 0.02, double w_late = 0.005) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  A(0, 0) = -1;
  A(1, 1) = -1;
  A.block(2, 2, 4, 4) = inner_A();
  A(0, 2) = 0.1;
  A(1, 4) = 0.1;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(6, 2);
  B(0, 0) = 1;
  B(1, 1) = 1;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(8, 2);
  E(1, 0) = 1;
  E(3, 1) = 1;
  SetpointMode m{.name = name,
                 .state_names = {"p_x", "v_x", "p_z", "v_z", "theta", "theta_dot", "T", "a"},
                 .references = refs,
                 .equilibrium_offset = Eigen::VectorXd::Zero(8),
                 .equilibrium_map = E,
                 .tracked = {1, 3, 4, 5, 6, 7},
                 .dynamics = {A, B, paper_disturbance(2, w_early, w_late)},
                 .initial_base = ProductSet(8),
                 .initial_shift = Eigen::MatrixXd::Zero(8, 2),
                 .constraints = std::move(X)};
  m.initial_base.add({1}, Box(vec({sx0}), vec({sx1}), Boundary::Open));
  m.initial_base.add({3}, Box(vec({sz0}), vec({sz1}), Boundary::Open));
  m.initial_base.add({4, 5, 6, 7}, Ball(Eigen::VectorXd::Zero(4), 0.2, Boundary::Open));
  return m;
}

inline SetpointMode cruise() {
  return velocity_mode("cruise", Box(vec({-3, -3}), vec({3, 3})), -3.5, 3.5, -3.5, 3.5, paper_constraints(-6, 6, -6, 6));
}
inline SetpointMode ascend() {
  return velocity_mode("ascend", Box(vec({2, -3}), vec({4, 0})), 1.5, 4.5, -3.5, 0.5, paper_constraints(1, 6, -6, 1));
}
inline SetpointMode descend() {
  return velocity_mode("descend", Box(vec({2, 0}), vec({4, 3})), 1.5, 4.5, -0.5, 3.5, paper_constraints(1, 6, -1, 6));
}

}  // namespace reach_test
