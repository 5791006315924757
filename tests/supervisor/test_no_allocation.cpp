// "No allocation after loading": this test binary counts every call of the global operator new
// and checks that the supervisor's queries and the plan executor make none.

#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <switchyard/supervisor/supervisor.hpp>

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace switchyard::supervisor;

TEST_CASE("supervisor: queries and the plan executor allocate nothing") {
  GuardTable t;
  t.state_dim = 2;
  t.coefficients = {1, 0, -1, -1, 0, 1, 1, 0};
  t.rows = {{0, 1, 1.0, 0.0, 0}, {3, 1, 1.0, 0.0, 1}, {6, 0, 10.0, 0.0, 0}};
  t.regions = {{0, 2, 1, 1}, {2, 3, 1, 1}};
  t.box_lower = {-1e9, 0.0};
  t.box_upper = {1e9, 1.0};
  t.boxes = {{0, 1, 0}, {1, 1, 0}};
  t.ref_values = {0.5, 0.25};
  t.modes = {{"a", 1, 0, 0, 1}, {"b", 1, 0, 0, 1}};
  t.transitions = {{0, 1, 1, 1, 0.0, 1.0, 0}};
  t.plan_steps = {{0, 0, 1}, {1, 1, 1}};
  t.plan_switches = {{0.0, 2.0}};
  const Supervisor s(t);
  PlanExecutor ex(s, SwitchRule::AfterEntryTime);
  std::vector<double> x{0.3, 0.0}, r{0.5};
  std::uint32_t out[4];
  const long before = allocations.load();
  long inside = 0;
  for (int k = 0; k < 1000; ++k) {
    x[0] = -2.0 + 0.004 * k;
    inside += s.initial_membership(0, r, x) == Membership::Inside;
    inside += s.constraint_membership(1, x) == Membership::Inside;
    inside += s.check_transition(0, r, r, x) == Refusal::None;
    inside += static_cast<long>(s.permitted_transitions(0, r, x, out));
    inside += s.check_plan_switch(0, SwitchRule::FirstEntry, 0.0, x) == Refusal::None;
    if (k % 100 == 0) ex.reset(0.0, x);
    inside += ex.step(0.01 * k, x).switched;
  }
  CHECK(allocations.load() == before);
  CHECK(inside > 0);
}
