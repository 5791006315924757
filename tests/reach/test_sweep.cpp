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
