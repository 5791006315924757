#include <doctest/doctest.h>

#include <cmath>
#include <sstream>

#include "paper_modes.hpp"

using namespace reach_test;

TEST_CASE("simulate: switch times located by bisection match the closed form") {
  // Stage 1: x' = -(x - 3) from 0: x = 3 (1 - e^{-t}) enters (2, 5) at t = ln 3.
  // Stage 2: x' = -(x + 1): from 2 leaves x > 0 ... enters (-inf, 0.5) at t1 + ln(3 / 1.5).
  Stage s1{.mode = "up", .field = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(-(x.array() - 3.0)); },
           .timed_field = {}, .enter_next = [](const Eigen::VectorXd& x) { return x(0) > 2 && x(0) < 5; },
           .constraint = [](const Eigen::VectorXd& x) { return x(0) > -1; }, .max_duration = 100};
  Stage s2{.mode = "down", .field = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(-(x.array() + 1.0)); },
           .timed_field = {}, .enter_next = [](const Eigen::VectorXd& x) { return x(0) < 0.5; }, .constraint = {},
           .max_duration = 100};
  Stage s3{.mode = "rest", .field = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(-x); }, .timed_field = {},
           .enter_next = {}, .constraint = {}, .max_duration = 1.0};
  const auto res = simulate({s1, s2, s3}, vec({0.0}));
  REQUIRE(res.completed);
  REQUIRE(res.switch_times.size() == 2);
  CHECK(res.switch_times[0] == doctest::Approx(std::log(3.0)).epsilon(1e-8));
  CHECK(res.switch_times[1] == doctest::Approx(std::log(3.0) + std::log(3.0 / 1.5)).epsilon(1e-8));
  CHECK(res.final_time == doctest::Approx(res.switch_times[1] + 1.0));
  CHECK(res.stage_of_sample.back() == 2);
  CHECK_FALSE(res.violation);
}

TEST_CASE("simulate: a constraint violation is reported with its time and state") {
  Stage s{.mode = "runaway", .field = [](const Eigen::VectorXd&) { return vec({1.0}); }, .timed_field = {},
          .enter_next = {}, .constraint = [](const Eigen::VectorXd& x) { return x(0) < 2.5; }, .max_duration = 10};
  const auto res = simulate({s}, vec({0.0}));
  REQUIRE(res.violation);
  CHECK(res.violation->time == doctest::Approx(2.5).epsilon(1e-8));
  CHECK_FALSE(res.completed);
}

TEST_CASE("simulate: the paper's plan hover -> cruise -> ascend on the linear error models") {
  const SetpointMode q1 = hover(), q2 = cruise(), q3 = ascend();
  const Eigen::VectorXd r1 = vec({0, 0}), r2 = vec({2, 0}), r3 = vec({3, -1});
  // Free coordinates (positions) integrate the velocities in the velocity modes.
  auto pos_rate = [](const Eigen::VectorXd& x) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(x.size());
    d(0) = x(1);
    d(2) = x(3);
    return d;
  };
  Stage a{.mode = "hover", .field = {}, .timed_field = error_dynamics_field(q1.dynamics.A, q1.dynamics.B, q1.tracked, q1.equilibrium(r1)),
          .enter_next = [&](const Eigen::VectorXd& x) { return in_initial(q2, r2, x); },
          .constraint = [&](const Eigen::VectorXd& x) { return contains(q1.constraints, x).holds(); }, .max_duration = 60};
  Stage b{.mode = "cruise", .field = {},
          .timed_field = error_dynamics_field(q2.dynamics.A, q2.dynamics.B, q2.tracked, q2.equilibrium(r2), {}, pos_rate),
          .enter_next = [&](const Eigen::VectorXd& x) { return in_initial(q3, r3, x); },
          .constraint = [&](const Eigen::VectorXd& x) { return contains(q2.constraints, x).holds(); }, .max_duration = 60};
  Stage c{.mode = "ascend", .field = {},
          .timed_field = error_dynamics_field(q3.dynamics.A, q3.dynamics.B, q3.tracked, q3.equilibrium(r3), {}, pos_rate),
          .enter_next = {}, .constraint = [&](const Eigen::VectorXd& x) { return contains(q3.constraints, x).holds(); },
          .max_duration = 5};
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(8);
  x0 << -2, -0.2, 1, 0.5, 0.05, 0, 0.05, 0;
  const auto res = simulate({a, b, c}, x0);
  CAPTURE(res.message);
  REQUIRE(res.completed);
  REQUIRE(res.switch_times.size() == 2);
  CHECK(in_initial(q2, r2, res.switch_states[0]));
  CHECK(in_initial(q3, r3, res.switch_states[1]));
  CHECK(res.switch_times[1] > res.switch_times[0]);
}
