#include <doctest/doctest.h>

#include <sstream>

#include "paper_modes.hpp"

using namespace reach_test;

TEST_CASE("sweep agrees with consistent_switch point by point; CSV and JSON") {
  const SetpointMode c = cruise(), s = ascend();
  const ModeTube t = mode_tube(c);
  SweepOptions so;
  so.points = {7, 7, 3, 3};
  so.progress = false;
  const auto res = sweep(c, s, t, so);
  REQUIRE(res.total == 7 * 7 * 3 * 3);
  CHECK(res.consistent + res.not_consistent + res.unknown == res.total);
  CHECK(res.consistent > 0);
  CHECK(res.not_consistent > 0);
  Eigen::VectorXd ri(2), rj(2);
  for (std::size_t q = 0; q < res.total; ++q) {
    res.point(q, ri, rj);
    const auto r = consistent_switch(c, s, ri, rj, t);
    CHECK(r.verdict == res.verdict[q]);
    if (r.verdict == Consistency::Consistent) {
      CHECK(static_cast<double>(res.entry_upper[q]) >= r.entry_upper);
      CHECK(static_cast<double>(res.entry_lower[q]) <= r.entry_lower);
    }
  }
  std::ostringstream csv, json;
  write_csv(csv, res);
  write_json(json, res);
  const std::string cs = csv.str();
  CHECK(std::count(cs.begin(), cs.end(), '\n') == static_cast<long>(res.total) + 1);
  CHECK(cs.rfind("r0,r1,r2,r3,verdict,entry_lower,entry_upper", 0) == 0);
  CHECK(json.str().find("\"consistent\":" + std::to_string(res.consistent)) != std::string::npos);
  SweepOptions bad;
  bad.points = {3, 3};
  CHECK_THROWS_AS(sweep(c, s, t, bad), std::invalid_argument);
}

TEST_CASE("sweep and consistent_switch agree on pairs decided at t* = 0 (fixed and moving sets)") {
  const SetpointMode s = ascend();
  const ModeTube t = mode_tube(s);
  SweepOptions so;
  so.points = {3};
  so.progress = false;
  const auto res = sweep(s, s, t, so);  // S_3 ⊆ S_3 for every pair of references
  CHECK(res.consistent == res.total);
  // Scalar sets moving with r: S(r) = r + (−1, 1) ⊆ S(r') = r' + (−1, 1) only for r = r'.
  const auto m = scalar_mode("m", 1.0, Box(vec({0}), vec({2})), 1.0, true);
  const ModeTube tm = mode_tube(m);
  const auto rm = sweep(m, m, tm, so);
  Eigen::VectorXd ri(1), rj(1);
  for (std::size_t q = 0; q < rm.total; ++q) {
    rm.point(q, ri, rj);
    const auto r = consistent_switch(m, m, ri, rj, tm);
    CAPTURE(ri(0));
    CAPTURE(rj(0));
    CHECK(r.verdict == rm.verdict[q]);
    if (ri(0) == rj(0)) CHECK(r.entry_upper == 0.0);
  }
}
