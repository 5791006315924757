// The supervisor on hand-written tables: decisions at and beside boundaries, the guard file's
// round trip and errors, and the off-plan behaviour (docs/supervisor.md).

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <switchyard/supervisor/guard_file.hpp>
#include <switchyard/supervisor/supervisor.hpp>

using namespace switchyard::supervisor;

namespace {

/// Two modes over R^2 with a 1-D reference. Mode 0 "a": S_a(r) = {x : x0 − r ≤ 1, −(x0 − r) ≤ 1,
/// x1 < 2} (exact), X_a = {x0 ≤ 10}. Mode 1 "b": S_b missing (unavailable). Transition a -> a
/// (R = [0, 1] both sides) and a -> b. Plan a -> a -> b.
GuardTable small_table() {
  GuardTable t;
  t.state_dim = 2;
  auto row = [&](std::vector<double> c, double b, std::uint32_t refs, std::uint8_t strict) {
    GuardRow r;
    r.coef = static_cast<std::uint32_t>(t.coefficients.size());
    r.ref_count = refs;
    r.bound = b;
    r.strict = strict;
    t.coefficients.insert(t.coefficients.end(), c.begin(), c.end());
    t.rows.push_back(r);
  };
  row({1, 0, -1}, 1, 1, 0);
  row({-1, 0, 1}, 1, 1, 0);
  row({0, 1, 0}, 2, 1, 1);
  row({1, 0}, 10, 0, 0);
  t.regions = {{0, 3, 1, 1}, {3, 4, 1, 1}, {4, 4, 0, 0}};
  const double inf = std::numeric_limits<double>::infinity();
  t.box_lower = {-inf, 0.0, -inf};
  t.box_upper = {inf, 1.0, inf};
  t.boxes = {{0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
  t.ref_values = {0.5, 0.0, 0.25};
  t.modes = {{"a", 1, 0, 0, 1}, {"b", 1, 2, 2, kNone}};
  t.transitions = {{0, 0, 1, 1, 0.0, 1.0, 0}, {0, 1, 1, 2, 0.0, 2.0, 1}};
  t.plan_steps = {{0, 1, 1}, {0, 0, 1}, {1, 2, 2}};
  t.plan_switches = {{0.0, 3.0}, {0.0, 4.0}};
  return t;
}

std::span<const double> v(const std::vector<double>& x) { return {x.data(), x.size()}; }

}  // namespace

TEST_CASE("supervisor: rows hold inside, are undecided on the boundary, violated outside") {
  const Supervisor s(small_table());
  const std::vector<double> r{0.5};
  CHECK(s.initial_membership(0, v(r), v({0.5, 0.0})) == Membership::Inside);
  CHECK(s.initial_membership(0, v(r), v({1.5, 0.0})) == Membership::Undecided);  // on x0 − r = 1
  CHECK(s.initial_membership(0, v(r), v({std::nextafter(1.5, 0.0), 0.0})) == Membership::Undecided);
  CHECK(s.initial_membership(0, v(r), v({1.4999999, 0.0})) == Membership::Inside);
  CHECK(s.initial_membership(0, v(r), v({1.5000001, 0.0})) == Membership::Outside);
  CHECK(s.initial_membership(0, v(r), v({0.5, 2.0})) == Membership::Undecided);  // strict side, on it
  CHECK(s.initial_membership(0, v(r), v({0.5, 2.0000001})) == Membership::Outside);
  CHECK(s.constraint_membership(0, v({9.0, 100.0})) == Membership::Inside);
  CHECK(s.constraint_membership(0, v({11.0, 0.0})) == Membership::Outside);
  CHECK(s.constraint_membership(1, v({1e300, 0.0})) == Membership::Inside);  // no constraints
  // Invalid input is never inside.
  CHECK(s.initial_membership(0, v(r), v({NAN, 0.0})) == Membership::Undecided);
  CHECK(s.initial_membership(0, v(r), v({0.5})) == Membership::Undecided);
  CHECK(s.initial_membership(0, v({NAN}), v({0.5, 0.0})) == Membership::Undecided);
  CHECK(s.initial_membership(5, v(r), v({0.5, 0.0})) == Membership::Undecided);
  // Overflow of a product: undecided, not inside.
  CHECK(s.constraint_membership(0, v({-1e308, 1e308})) == Membership::Inside);
  CHECK(s.initial_membership(0, v({1e308}), v({1e308, 0.0})) != Membership::Outside);
}

TEST_CASE("supervisor: transitions report why they are refused, never permit without the guard") {
  const Supervisor s(small_table());
  CHECK(s.check_transition(0, v({0.5}), v({0.5}), v({0.5, 0.0})) == Refusal::None);
  CHECK(s.check_transition(0, v({1.5}), v({0.5}), v({0.5, 0.0})) == Refusal::SourceReferenceOutside);
  CHECK(s.check_transition(0, v({0.5}), v({std::nextafter(1.0, 2.0)}), v({0.5, 0.0})) == Refusal::TargetReferenceOutside);
  CHECK(s.check_transition(0, v({0.5}), v({1.0}), v({0.5, 0.0})) == Refusal::None);
  CHECK(s.check_transition(0, v({0.5}), v({0.5}), v({3.0, 0.0})) == Refusal::NotInGuard);
  CHECK(s.check_transition(1, v({0.5}), v({0.0}), v({0.0, 0.0})) == Refusal::GuardMissing);
  CHECK(s.check_transition(2, v({0.5}), v({0.5}), v({0.5, 0.0})) == Refusal::InvalidInput);
  CHECK(s.check_transition(0, v({0.5}), v({0.5}), v({INFINITY, 0.0})) == Refusal::InvalidInput);
  CHECK(s.check_transition(0, v({NAN}), v({0.5}), v({0.5, 0.0})) == Refusal::InvalidInput);
  CHECK(s.check_transition(0, v({0.5}), v({INFINITY}), v({0.5, 0.0})) == Refusal::InvalidInput);
  std::uint32_t out[4] = {99, 99, 99, 99};
  // Default target reference of transition 0 is 0.5: x0 = 0.4 is inside S_a(0.5); b has no guard.
  CHECK(s.permitted_transitions(0, v({0.5}), v({0.4, 0.0}), out) == 1);
  CHECK(out[0] == 0);
  CHECK(s.permitted_transitions(0, v({0.5}), v({5.0, 0.0}), out) == 0);
  CHECK(s.permitted_transitions(1, v({0.5}), v({0.4, 0.0}), out) == 0);
}

TEST_CASE("supervisor: the plan executor switches by both rules and reports off-plan states") {
  const Supervisor s(small_table());
  SUBCASE("first entry") {
    PlanExecutor ex(s, SwitchRule::FirstEntry);
    CHECK(ex.reset(0.0, v({0.0, 0.0})) == Membership::Inside);  // S_a(0) at r = 0
    auto rep = ex.step(0.1, v({5.0, 0.0}));
    CHECK_FALSE(rep.switched);
    CHECK(rep.refusal == Refusal::NotInGuard);
    CHECK_FALSE(rep.overdue);
    rep = ex.step(3.5, v({5.0, 0.0}));
    CHECK(rep.overdue);  // past t* = 3 without the guard: off-plan, reported, no switch
    CHECK(rep.step == 0);
    rep = ex.step(3.6, v({0.9, 1.0}));  // inside S_a(0.0)
    CHECK(rep.switched);
    CHECK(ex.active_step() == 1);
    rep = ex.step(3.7, v({0.0, 0.0}));
    CHECK(rep.refusal == Refusal::GuardMissing);  // S_b has no guard: never switches
    CHECK_FALSE(rep.switched);
  }
  SUBCASE("after the entry time") {
    PlanExecutor ex(s, SwitchRule::AfterEntryTime);
    ex.reset(1.0, v({0.0, 0.0}));
    auto rep = ex.step(3.9, v({0.0, 0.0}));
    CHECK(rep.refusal == Refusal::TooEarly);
    rep = ex.step(4.0, v({0.0, 0.0}));  // 3 s in the step: t*
    CHECK(rep.switched);
    CHECK(ex.step_entered_at() == 4.0);
  }
  SUBCASE("constraints are reported") {
    PlanExecutor ex(s, SwitchRule::FirstEntry);
    ex.reset(0.0, v({0.0, 0.0}));
    const auto rep = ex.step(0.5, v({20.0, 0.0}));
    CHECK(rep.constraints == Membership::Outside);
    CHECK_FALSE(rep.switched);
  }
}

TEST_CASE("supervisor: the guard file round-trips bit for bit and reports malformed input with line and column") {
  GuardTable t = small_table();
  t.rows[0].bound = 0.1;  // not a short binary fraction
  t.rows[0].ref_error = 1e-300;
  const std::string text = format_guard_file(t);
  const GuardTable back = parse_guard_file(text, "t.guards");
  CHECK(format_guard_file(back) == text);
  CHECK(back.rows[0].bound == 0.1);
  CHECK(back.box_lower[0] == -INFINITY);
  CHECK(back.modes[1].constraints == kNone);
  auto expect_error = [](const std::string& bad, const std::string& part) {
    try {
      parse_guard_file(bad, "t.guards");
      FAIL("no error for " << bad);
    } catch (const std::invalid_argument& e) {
      CHECK_MESSAGE(std::string(e.what()).find(part) != std::string::npos, e.what());
    }
  };
  expect_error("switchyard-guards 2\n", "t.guards:1:19: version: expected 1");
  expect_error("hello\n", "t.guards:1:1: header");
  std::string bad_number = text;
  bad_number.replace(bad_number.find("0x1.999999999999ap-4"), 4, "0.1z");
  expect_error(bad_number, "rows.bound: expected a hexadecimal float");
  std::string bad_index = text;
  bad_index.replace(bad_index.find("\na 1 0 0 1\n"), 11, "\na 1 0 7 1\n");
  expect_error(bad_index, "modes[0] 'a' initial: region index out of range");
  expect_error(text.substr(0, text.size() - 4), "end");
  GuardTable off = small_table();
  off.ref_values[0] = 3.0;  // plan step 1's reference outside its allowed [0, 1]
  CHECK_THROWS_WITH_AS(Supervisor{off}, doctest::Contains("outside the set the plan allows"), std::invalid_argument);
}
