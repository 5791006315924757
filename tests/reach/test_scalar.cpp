#include <doctest/doctest.h>

#include <cmath>

#include "helpers.hpp"

using namespace reach_test;

TEST_CASE("scalar moving set into a fixed open interval: verdicts and t* on both sides") {
  // x' = -(x - r), S_i(r) = r + (-1, 1), target (2, 5) open, fixed.
  const double a = 1.0, eps = 1.0;
  SetpointMode from = scalar_mode("from", a, Box(vec({-10}), vec({10})), eps, true);
  SetpointMode to = scalar_mode("to", 2.0, Box(vec({0}), vec({1})), 0, false, 2.0, 5.0);
  TubeOptions opt;
  opt.step = 0.01;
  opt.horizon = 30;
  const ModeTube tube = mode_tube(from, opt);
  for (double r : {2.3, 3.0, 3.5, 4.2, 4.9}) {
    const auto res = consistent_switch(from, to, vec({r}), vec({0.5}), tube);
    CAPTURE(r);
    CAPTURE(res.reason);
    REQUIRE(res.verdict == Consistency::Consistent);
    // Closed form: the set r ± e^{-t} is inside (2, 5) once e^{-t} < min(r - 2, 5 - r).
    const double d = std::min(r - 2.0, 5.0 - r);
    const double tstar = d >= eps ? 0.0 : std::log(eps / d) / a;
    CHECK(res.entry_upper >= tstar - 1e-12);
    CHECK(res.entry_upper <= tstar + 2 * opt.step + 1e-9);
    // Earliest possible entry: the upper end r + 1 reaches 2 when r + 1 > 2 at t = 0.
    CHECK(res.entry_lower <= res.entry_upper);
  }
  for (double r : {-3.0, 1.9, 5.1, 8.0}) {
    const auto res = consistent_switch(from, to, vec({r}), vec({0.5}), tube);
    CAPTURE(r);
    CAPTURE(res.reason);
    CHECK(res.verdict == Consistency::NotConsistent);
    REQUIRE(res.witness);
    CHECK((*res.witness)(0) == doctest::Approx(r));
  }
}

TEST_CASE("scalar: earliest entry time from a set that starts outside") {
  // S_i(r) = r + [-1, 1] with r = 10: the lowest state 9 decays to 10 from below... entry into
  // (12, 20) never happens; into (2, 9.5) needs x to go down: x(t) = 10 + e0 e^{-t}, e0 in [-1, 1].
  SetpointMode from = scalar_mode("from", 1.0, Box(vec({-20}), vec({20})), 1.0, true);
  SetpointMode to = scalar_mode("to", 1.0, Box(vec({0}), vec({1})), 0, false, 4.0, 12.0);
  TubeOptions opt;
  opt.step = 0.01;
  opt.horizon = 30;
  const ModeTube tube = mode_tube(from, opt);
  // r = 3: S_i = [2, 4] below the target (4, 12): states rise toward 3 ... never enter.
  auto res = consistent_switch(from, to, vec({3.0}), vec({0.5}), tube);
  CHECK(res.verdict == Consistency::NotConsistent);
  // r = 14 from [13, 15]: never below 12. Not consistent.
  res = consistent_switch(from, to, vec({14.0}), vec({0.5}), tube);
  CHECK(res.verdict == Consistency::NotConsistent);
  // r = 11.5: S_i = [10.5, 12.5]; the top state 12.5 enters (4, 12) when 11.5 + e^{-t} < 12: t > ln 2.
  res = consistent_switch(from, to, vec({11.5}), vec({0.5}), tube);
  REQUIRE(res.verdict == Consistency::Consistent);
  CHECK(res.entry_upper == doctest::Approx(std::log(2.0)).epsilon(0.03));
  CHECK(res.entry_lower == 0.0);
}

TEST_CASE("scalar: fixed initial set, equilibrium on the boundary is Unknown, not a false verdict") {
  SetpointMode from = scalar_mode("from", 2.0, Box(vec({-10}), vec({10})), 0, false, -1.0, 1.0);
  SetpointMode to = scalar_mode("to", 1.0, Box(vec({0}), vec({1})), 0, false, 2.0, 5.0);
  const ModeTube tube = mode_tube(from, {});
  // From (-1, 1) the states stay below 5 for ever and do enter (2, 5): x(t) = 5 - (4..6) e^{-2t}.
  const auto edge = consistent_switch(from, to, vec({5.0}), vec({0.5}), tube);
  CHECK(edge.verdict == Consistency::Consistent);
  // A set moving with r = 5: half of it stays above 5 for ever (not consistent), but the
  // equilibrium sits on the boundary, so the only proof we know does not apply: Unknown.
  SetpointMode mov = scalar_mode("mov", 2.0, Box(vec({-10}), vec({10})), 1.0, true);
  TubeOptions o;
  o.horizon = 20;
  const ModeTube mt = mode_tube(mov, o);
  const auto on = consistent_switch(mov, to, vec({5.0}), vec({0.5}), mt);
  CHECK(on.verdict == Consistency::Unknown);
  const auto in = consistent_switch(from, to, vec({4.0}), vec({0.5}), tube);
  CHECK(in.verdict == Consistency::Consistent);
  // x(t) = r + (x0 - r) e^{-2t}, x0 in (-1, 1): the worst state x0 = -1 is above 2 when
  // 4 - 5 e^{-2t} > 2, t > ln(2.5)/2.
  CHECK(in.entry_upper >= std::log(2.5) / 2 - 1e-12);
  CHECK(in.entry_upper <= std::log(2.5) / 2 + 0.11);
}
