// restrict_to_assumption1 on a hand-made 2 x 2 matrix, where the restricted graph is known by
// construction, and the planner's refusals outside the proven references.

#include <doctest/doctest.h>

#include <switchyard/graph.hpp>
#include <switchyard/graph/assumption1.hpp>

using namespace switchyard;
using namespace switchyard::graph;

namespace {

Box box1(double lo, double hi) { return Box(Eigen::VectorXd::Constant(1, lo), Eigen::VectorXd::Constant(1, hi)); }

reach::PairAnalysis product(Box from, Box to) {
  reach::PairAnalysis p;
  p.verdict = reach::Consistency::Consistent;
  p.shape = reach::ProductShape::Product;
  p.from_refs = std::move(from);
  p.to_refs = std::move(to);
  p.entry_upper = 1.0;
  p.reason = "by construction";
  return p;
}

reach::InvarianceResult proven_on(Box b) {
  reach::InvarianceResult r;
  r.verdict = reach::InvarianceVerdict::ProvenOnPart;
  r.references = std::move(b);
  r.reason = "by construction";
  return r;
}

}  // namespace

TEST_CASE("assumption1: pairs restricted to the proven references, a mode proven nowhere has no transitions") {
  const std::vector<std::string> names{"a", "b"};
  // a -> b over [0, 6] x [0, 6], b -> a over [0, 6] x [0, 6], a -> a over [5, 6] x [5, 6].
  std::vector<reach::PairAnalysis> pairs{product(box1(5, 6), box1(5, 6)), product(box1(0, 6), box1(0, 6)),
                                         product(box1(0, 6), box1(0, 6)), reach::PairAnalysis{}};
  pairs[3].reason = "unknown by construction";
  std::vector<reach::InvarianceResult> a1{proven_on(box1(0, 4.5)), proven_on(box1(1, 2))};
  restrict_to_assumption1(pairs, a1, names);
  ConsistentGraph g = consistent_graph(names, pairs);
  g.assumption1 = a1;
  // a -> a missed a's proven part: unknown, naming Assumption 1 and the mode.
  const Rejection* aa = g.rejection(0, 0);
  REQUIRE(aa != nullptr);
  CHECK(aa->kind == RejectionKind::Unknown);
  CHECK(aa->reason.find("Assumption 1") != std::string::npos);
  CHECK(aa->reason.find("mode a") != std::string::npos);
  const Transition* ab = g.transition(0, 1);
  REQUIRE(ab != nullptr);
  CHECK(ab->from_refs.upper()(0) == 4.5);
  CHECK(ab->to_refs.lower()(0) == 1.0);
  CHECK(ab->to_refs.upper()(0) == 2.0);
  // The planner: a target reference outside b's proven part is refused, one inside is planned.
  const Planner planner(g, {box1(0, 6), box1(0, 6)});
  PlanRequest req;
  req.from = 0;
  req.to = 1;
  req.to_ref = Eigen::VectorXd::Constant(1, 5.0);
  PlanResult res = planner.plan(req);
  CHECK(res.status == PlanStatus::BadReference);
  CHECK(res.message.find("where Assumption 1 is proven for mode b") != std::string::npos);
  req.to_ref = Eigen::VectorXd::Constant(1, 1.5);
  res = planner.plan(req);
  REQUIRE(res.status == PlanStatus::Found);
  for (const PlanStep& s : res.plan->steps) CHECK(box_contains(*a1[s.mode].references, s.reference));
  // A mode proven nowhere: every pair into or out of it is unknown; no plan ends in it.
  std::vector<reach::PairAnalysis> pairs2{product(box1(0, 6), box1(0, 6)), product(box1(0, 6), box1(0, 6)),
                                          product(box1(0, 6), box1(0, 6)), product(box1(0, 6), box1(0, 6))};
  std::vector<reach::InvarianceResult> a2{proven_on(box1(0, 6)), reach::InvarianceResult{}};
  a2[1].reason = "nothing proven by construction";
  restrict_to_assumption1(pairs2, a2, names);
  ConsistentGraph g2 = consistent_graph(names, pairs2);
  g2.assumption1 = a2;
  CHECK(g2.transitions.size() == 1);  // a -> a only
  const Rejection* ab2 = g2.rejection(0, 1);
  REQUIRE(ab2 != nullptr);
  CHECK(ab2->reason.find("not proven for mode b for any reference") != std::string::npos);
  const Planner planner2(g2, {box1(0, 6), box1(0, 6)});
  PlanRequest req2;
  req2.from = 0;
  req2.to = 1;
  const PlanResult res2 = planner2.plan(req2);
  CHECK(res2.status == PlanStatus::NoPath);
  CHECK(res2.message.find("no plan may end in it") != std::string::npos);
}
