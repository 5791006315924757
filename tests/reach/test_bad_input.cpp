#include <doctest/doctest.h>

#include "paper_modes.hpp"

using namespace reach_test;

TEST_CASE("validate: clear errors for malformed modes") {
  auto msg = [](const SetpointMode& m) -> std::string {
    try {
      validate(m);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  SetpointMode m = cruise();
  CHECK(msg(m).empty());
  SetpointMode a = m;
  a.dynamics.A(0, 0) = 0.5;
  CHECK(msg(a).find("Hurwitz") != std::string::npos);
  SetpointMode b = m;
  b.dynamics.A = Eigen::MatrixXd::Identity(3, 3) * -1;
  CHECK(msg(b).find("dynamics.A") != std::string::npos);
  SetpointMode c = m;
  c.dynamics.A(1, 1) = std::nan("");
  CHECK(msg(c).find("NaN") != std::string::npos);
  SetpointMode d = m;
  d.initial_base = ProductSet(8);
  d.initial_base.add({1}, Box(vec({-1}), vec({1})));  // v_z and inner unbounded
  CHECK(msg(d).find("bounded") != std::string::npos);
  SetpointMode e = m;
  e.initial_base.add({0}, Box(vec({-1}), vec({1})));  // bounds the free p_x
  CHECK(msg(e).find("free") != std::string::npos);
  SetpointMode f = m;
  f.initial_base = ProductSet(8);
  f.initial_base.add({1}, Box(vec({1}), vec({1}), Boundary::Open));  // empty
  CHECK(msg(f).find("empty") != std::string::npos);
  SetpointMode g = m;
  g.equilibrium_map = Eigen::MatrixXd::Zero(8, 3);
  CHECK(msg(g).find("equilibrium_map") != std::string::npos);
  SetpointMode h = m;
  h.dynamics.disturbance[0].until = std::numeric_limits<double>::infinity();
  CHECK(msg(h).find("until") != std::string::npos);
  CHECK_THROWS_AS(mode_tube(a), std::invalid_argument);
  TubeOptions o;
  o.step = 0;
  CHECK_THROWS_AS(mode_tube(m, o), std::invalid_argument);
}

TEST_CASE("consistent_switch: bad references and mismatched tubes") {
  const SetpointMode c = cruise(), s = ascend(), hv = hover();
  const ModeTube t = mode_tube(c);
  CHECK_THROWS_AS(consistent_switch(c, s, vec({0, 0, 0}), vec({3, -1}), t), std::invalid_argument);
  CHECK_THROWS_AS(consistent_switch(c, s, vec({5, 0}), vec({3, -1}), t), std::invalid_argument);  // outside R_2
  CHECK_THROWS_AS(consistent_switch(c, s, vec({std::nan(""), 0}), vec({3, -1}), t), std::invalid_argument);
  CHECK_THROWS_AS(consistent_switch(s, c, vec({3, -1}), vec({0, 0}), t), std::invalid_argument);  // tube of c
  SetpointMode small = c;
  small.name = "small";
  CHECK_THROWS_AS(analyse_pair(small, s, t), std::invalid_argument);
}

TEST_CASE("simulate: bad input") {
  CHECK_THROWS_AS(simulate({}, vec({0})), std::invalid_argument);
  Stage st{.mode = "a", .field = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(-x); }, .timed_field = {},
           .enter_next = {}, .constraint = {}, .max_duration = 1};
  CHECK_THROWS_AS(simulate({st, st}, vec({1})), std::invalid_argument);  // first stage needs enter_next
  CHECK_THROWS_AS(simulate({st}, vec({std::nan("")})), std::invalid_argument);
}
