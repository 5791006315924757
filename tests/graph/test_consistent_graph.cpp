// Algorithm 1 and the planner on hand-made N x N PairAnalysis matrices, where the graph is
// known by construction.

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include <fmt/format.h>

#include <switchyard/graph.hpp>

using namespace switchyard;
using namespace switchyard::graph;
using reach::Consistency;
using reach::PairAnalysis;
using reach::ProductShape;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Box box1(double lo, double hi, Boundary b = Boundary::Closed) {
  return Box(Eigen::VectorXd::Constant(1, lo), Eigen::VectorXd::Constant(1, hi), b);
}

PairAnalysis product(Box from, Box to, double t_lo, double t_hi) {
  PairAnalysis p;
  p.verdict = Consistency::Consistent;
  p.shape = ProductShape::Product;
  p.from_refs = std::move(from);
  p.to_refs = std::move(to);
  p.entry_lower = t_lo;
  p.entry_upper = t_hi;
  p.reason = "hand-made product";
  return p;
}

PairAnalysis not_consistent(std::string why) {
  PairAnalysis p;
  p.verdict = Consistency::NotConsistent;
  p.shape = ProductShape::Empty;
  p.reason = std::move(why);
  return p;
}

/// A small library of 1-D modes whose pair matrix we write by hand.
struct Hand {
  std::vector<std::string> names;
  std::vector<PairAnalysis> pairs;
  std::vector<Box> refs;
  explicit Hand(std::vector<std::string> n) : names(std::move(n)) {
    const std::size_t N = names.size();
    for (std::size_t i = 0; i < N * N; ++i) {
      pairs.push_back(not_consistent(fmt::format("hand-made: {} -/-> {}", names[i / N], names[i % N])));
    }
    for (std::size_t i = 0; i < N; ++i) refs.push_back(box1(-10, 10));
  }
  std::uint32_t id(const std::string& s) const {
    return static_cast<std::uint32_t>(std::find(names.begin(), names.end(), s) - names.begin());
  }
  PairAnalysis& at(const std::string& a, const std::string& b) { return pairs[id(a) * names.size() + id(b)]; }
};

bool has_link(const ConsistentGraph& g, const std::string& entry, const std::string& exit) {
  for (std::size_t a = 0; a < g.transitions.size(); ++a) {
    if (g.submode_name(2 * a + 1) != entry) continue;
    for (std::uint64_t k = g.link_offsets[a]; k < g.link_offsets[a + 1]; ++k) {
      if (g.submode_name(2 * std::size_t{g.link_targets[k]}) == exit) return true;
    }
  }
  return false;
}

std::vector<std::string> sequence(const ConsistentGraph& g, const Plan& p) {
  std::vector<std::string> s;
  for (const auto& st : p.steps) s.push_back(g.modes[st.mode]);
  return s;
}

/// A: can only be left; D: can only be entered; E: a target nothing can reach (only F enters E,
/// and nothing enters F). (B, B) is a non-product R^ij.
Hand known() {
  Hand h({"A", "B", "C", "D", "E", "F"});
  h.at("A", "B") = product(box1(-10, 10), box1(0, 1), 0.0, 1.0);
  h.at("B", "C") = product(box1(2, 3), box1(-10, 10), 0.5, 2.0);  // needs r_B in [2, 3]: no link from A->B
  h.at("B", "D") = product(box1(0.5, 2), box1(-1, 1), 0.0, 3.0);  // linked from A->B ([0,1] ∩ [0.5,2])
  h.at("D", "D") = not_consistent("D holds");
  h.at("A", "C") = product(box1(-10, 10), box1(5, 6), 0.0, 10.0);
  h.at("C", "D") = product(box1(5.5, 7), box1(0, 1), 0.0, 1.0);
  h.at("F", "E") = product(box1(-10, 10), box1(-10, 10), 0.0, 1.0);
  PairAnalysis& bb = h.at("B", "B");
  bb.verdict = Consistency::Consistent;
  bb.shape = ProductShape::NotProduct;
  bb.reason = "hand-made: R^BB = {|r - r'| < 1}";
  bb.largest_product = std::pair{box1(0, 0.4), box1(0.2, 0.6)};
  return h;
}

}  // namespace

TEST_CASE("Algorithm 1 on a hand-made library: transitions, rejections, submodes, links") {
  Hand h = known();
  const ConsistentGraph g = consistent_graph(h.names, h.pairs);
  CHECK(g.transitions.size() == 6);
  CHECK(g.rejected.size() == 36 - 6);
  CHECK(g.submode_count() == 12);
  REQUIRE(g.transition(h.id("A"), h.id("B")) != nullptr);
  CHECK(g.transition(h.id("B"), h.id("B")) == nullptr);
  const Rejection* bb = g.rejection(h.id("B"), h.id("B"));
  REQUIRE(bb != nullptr);
  CHECK(bb->kind == RejectionKind::NotProduct);
  CHECK(bb->reason.find("|r - r'|") != std::string::npos);
  CHECK(g.rejection(h.id("D"), h.id("A"))->kind == RejectionKind::NotConsistent);
  CHECK(g.rejection(h.id("A"), h.id("B")) == nullptr);

  // The paper's naming: q_B^AB is the submode of B entered from A.
  CHECK(g.submode_name(2 * 0) == "A^A-B");
  CHECK(g.submode_name(2 * 0 + 1) == "B^A-B");

  // Links: R_B^AB = [0,1] meets R_B^BD = [0.5,2] but not R_B^BC = [2,3].
  CHECK(has_link(g, "B^A-B", "B^B-D"));
  CHECK_FALSE(has_link(g, "B^A-B", "B^B-C"));
  CHECK(has_link(g, "C^A-C", "C^C-D"));  // [5,6] ∩ [5.5,7]
  CHECK_FALSE(has_link(g, "C^B-C", "C^C-D") == false);  // [-10,10] ∩ [5.5,7] ≠ ∅
  CHECK(g.link_count() == 3);

  // A can only be left, D only entered.
  CHECK(g.in_offsets[h.id("A") + 1] - g.in_offsets[h.id("A")] == 0);
  CHECK(g.out_offsets[h.id("A") + 1] - g.out_offsets[h.id("A")] == 2);
  CHECK(g.out_offsets[h.id("D") + 1] - g.out_offsets[h.id("D")] == 0);
  CHECK(g.in_offsets[h.id("D") + 1] - g.in_offsets[h.id("D")] == 2);
  CHECK(g.edge_density() == doctest::Approx(6.0 / 36.0));
}

TEST_CASE("product cover (beyond the paper) turns a non-product R^ij into its own pair of submodes") {
  Hand h = known();
  const ConsistentGraph plain = consistent_graph(h.names, h.pairs);
  const ConsistentGraph g = consistent_graph(h.names, h.pairs, GraphOptions{true});
  CHECK(g.transitions.size() == plain.transitions.size() + 1);
  const Transition* t = g.transition(h.id("B"), h.id("B"));
  REQUIRE(t != nullptr);
  CHECK(t->origin == Origin::ProductCover);
  CHECK(t->from_refs.upper()(0) == 0.4);
  // B^A-B ([0,1]) now links to the cover's exit B^B-B* (R = [0, 0.4]) and the cover's entry B^B-B*' ([0.2,0.6]) to B^B-D.
  CHECK(has_link(g, "B^A-B", "B^B-B*"));
  CHECK(has_link(g, "B^B-B*'", "B^B-D"));  // from the entry copy (primed)
}

TEST_CASE("box intersection: closed boxes may touch, open ones need an interior") {
  CHECK(intersects(box1(0, 1), box1(1, 2)));
  CHECK_FALSE(intersects(box1(0, 1, Boundary::Open), box1(1, 2)));
  CHECK_FALSE(intersects(box1(0, 1), box1(1.0000001, 2)));
  CHECK(intersects(box1(-inf, inf), box1(3, 3)));
  const Box i = intersection(box1(0, 2), box1(1, 5));
  CHECK(i.lower()(0) == 1);
  CHECK(i.upper()(0) == 2);
  CHECK_THROWS_AS(intersection(box1(0, 1), box1(2, 3)), std::invalid_argument);
}

TEST_CASE("plans: fewest switches, least time, references inside the required sets") {
  Hand h = known();
  const ConsistentGraph g = consistent_graph(h.names, h.pairs);
  const Planner planner(g, h.refs);

  PlanRequest rq{h.id("A"), h.id("D"), std::nullopt, std::nullopt, Cost::Switches};
  PlanResult r = planner.plan(rq);
  REQUIRE(r.status == PlanStatus::Found);
  CHECK(sequence(g, *r.plan) == std::vector<std::string>{"A", "B", "D"});
  // r_B must lie in R_B^AB ∩ R_B^BD = [0.5, 1]: the centre.
  CHECK(r.plan->steps[1].reference(0) == doctest::Approx(0.75));
  CHECK(r.plan->submodes.size() == 4);
  CHECK(g.submode_name(r.plan->submodes[1]) == "B^A-B");
  CHECK(g.submode_name(r.plan->submodes[2]) == "B^B-D");
  CHECK(r.plan->time_bound == doctest::Approx(1.0 + 3.0));

  // Least time: A -> C -> D costs 10 + 1 = 11 > 4, so the same; make A -> B slow.
  h.at("A", "B").entry_upper = 20.0;
  const ConsistentGraph g2 = consistent_graph(h.names, h.pairs);
  const Planner p2(g2, h.refs);
  rq.cost = Cost::Time;
  r = p2.plan(rq);
  REQUIRE(r.status == PlanStatus::Found);
  CHECK(sequence(g2, *r.plan) == std::vector<std::string>{"A", "C", "D"});
  CHECK(r.plan->time_bound == doctest::Approx(11.0));
  CHECK(r.plan->steps[1].reference(0) == doctest::Approx(5.75));  // [5,6] ∩ [5.5,7]
  rq.cost = Cost::Switches;
  r = p2.plan(rq);
  CHECK(r.plan->switches.size() == 2);

  // A target that can be reached through C only: r_D must be in R_D^CD = [0, 1] and R_D^BD = [-1,1].
  rq.to_ref = Eigen::VectorXd::Constant(1, -0.5);
  r = planner.plan(rq);
  REQUIRE(r.status == PlanStatus::Found);
  CHECK(sequence(g, *r.plan) == std::vector<std::string>{"A", "B", "D"});
  CHECK(r.plan->steps.back().reference(0) == -0.5);
}

TEST_CASE("plans: rejected references and unreachable targets say why") {
  Hand h = known();
  const ConsistentGraph g = consistent_graph(h.names, h.pairs);
  const Planner planner(g, h.refs);

  // Outside R_A.
  PlanResult r = planner.plan({h.id("A"), h.id("D"), Eigen::VectorXd::Constant(1, 11.0), std::nullopt, Cost::Switches});
  CHECK(r.status == PlanStatus::BadReference);
  CHECK(r.message.find("outside R_A") != std::string::npos);

  // Inside R_D, but no transition into D accepts it.
  r = planner.plan({h.id("A"), h.id("D"), std::nullopt, Eigen::VectorXd::Constant(1, 5.0), Cost::Switches});
  CHECK(r.status == PlanStatus::BadReference);
  CHECK(r.message.find("target reference [5] is not in") != std::string::npos);

  // E is only entered from F, which nothing enters: the blocking pairs are named.
  r = planner.plan({h.id("A"), h.id("E"), std::nullopt, std::nullopt, Cost::Switches});
  REQUIRE(r.status == PlanStatus::NoPath);
  CHECK_FALSE(r.plan.has_value());
  CHECK(r.message.find("{A, B, C, D}") != std::string::npos);
  bool names_ae = false;
  for (const auto& b : r.blocking) names_ae = names_ae || (b.from == h.id("A") && b.to == h.id("E") && b.reason == "hand-made: A -/-> E");
  CHECK(names_ae);
  CHECK(r.blocking.size() == 4);

  // A missing submode link blocks B -> C from A: (B, C) is a transition, but R_B^AB ∩ R_B^BC = ∅.
  Hand h2({"A", "B", "C"});
  h2.at("A", "B") = product(box1(-10, 10), box1(0, 1), 0.0, 1.0);
  h2.at("B", "C") = product(box1(2, 3), box1(-10, 10), 0.0, 1.0);
  const ConsistentGraph g3 = consistent_graph(h2.names, h2.pairs);
  const Planner p3(g3, h2.refs);
  r = p3.plan({h2.id("A"), h2.id("C"), std::nullopt, std::nullopt, Cost::Switches});
  REQUIRE(r.status == PlanStatus::NoPath);
  bool link_named = false;
  for (const auto& b : r.blocking) link_named = link_named || b.reason.find("do not intersect") != std::string::npos;
  CHECK(link_named);

  // Same mode, no reference change: zero switches.
  r = planner.plan({h.id("B"), h.id("B"), std::nullopt, std::nullopt, Cost::Switches});
  REQUIRE(r.status == PlanStatus::Found);
  CHECK(r.plan->switches.empty());
}

TEST_CASE("choose_reference picks finite points, preferring the given one on unbounded coordinates") {
  CHECK(choose_reference(box1(2, 4))(0) == 3.0);
  CHECK(choose_reference(box1(-inf, inf))(0) == 0.0);
  CHECK(choose_reference(box1(-inf, inf), Eigen::VectorXd::Constant(1, 7.0))(0) == 7.0);
  CHECK(choose_reference(box1(2, inf))(0) == 2.0);
  CHECK(choose_reference(box1(2, inf, Boundary::Open))(0) == 3.0);
  CHECK(choose_reference(box1(-inf, -5))(0) == -5.0);
}

namespace {
/// Random pair matrices: links checked against a direct evaluation of R_j^ij ∩ R_j^jk ≠ ∅.
void random_links(std::size_t N, std::uint64_t seed, double density) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < N; ++i) names.push_back(fmt::format("m{}", i));
  std::vector<PairAnalysis> pairs(N * N);
  const Eigen::Index m = 2;
  auto rbox = [&] {
    Eigen::VectorXd lo(m), hi(m);
    for (Eigen::Index d = 0; d < m; ++d) {
      const double a = u(rng) * 10, w = u(rng) * 4;
      lo(d) = a;
      hi(d) = a + w;
    }
    return Box(lo, hi, u(rng) < 0.2 ? Boundary::Open : Boundary::Closed);
  };
  for (auto& p : pairs) p = u(rng) < density ? product(rbox(), rbox(), 0, 1) : not_consistent("random");
  const ConsistentGraph g = consistent_graph(names, pairs);
  std::size_t expected = 0;
  for (std::size_t a = 0; a < g.transitions.size(); ++a) {
    std::vector<std::uint32_t> want;
    for (std::size_t b = 0; b < g.transitions.size(); ++b) {
      if (g.transitions[a].to == g.transitions[b].from && intersects(g.transitions[a].to_refs, g.transitions[b].from_refs)) {
        want.push_back(static_cast<std::uint32_t>(b));
      }
    }
    expected += want.size();
    const std::vector<std::uint32_t> got(g.link_targets.begin() + static_cast<std::ptrdiff_t>(g.link_offsets[a]),
                                         g.link_targets.begin() + static_cast<std::ptrdiff_t>(g.link_offsets[a + 1]));
    REQUIRE(got == want);
  }
  CHECK(g.link_count() == expected);
}
}  // namespace

TEST_CASE("submode links agree with a direct evaluation (random matrices)") {
  for (std::uint64_t s = 1; s <= 5; ++s) random_links(30, s, 0.3);
}

TEST_SUITE("long") {
  TEST_CASE("submode links agree with a direct evaluation (many random matrices)") {
    for (std::uint64_t s = 1; s <= 200; ++s) random_links(60, s, 0.05 + 0.004 * static_cast<double>(s));
  }
}

TEST_CASE("results given up to the graph: the same graph, each result held once") {
  // A synthetic library has every kind of pair (transitions, each rejection kind, witnesses,
  // explanations); product_cover adds cover transitions.
  for (bool cover : {false, true}) {
    CAPTURE(cover);
    const ModeLibrary lib = synthetic_library(9, 7);
    BuildOptions kept = BuildOptions::from(lib.analysis);
    kept.graph.product_cover = cover;
    const BuiltGraph a = build_graph(lib, kept);
    REQUIRE(a.pairs.size() == 81);
    std::vector<reach::PairAnalysis> copy = a.pairs;
    const ConsistentGraph moved = consistent_graph(a.graph.modes, std::move(copy), kept.graph);
    CHECK(copy.empty());
    CHECK(graph_json(moved) == graph_json(consistent_graph(a.graph.modes, a.pairs, kept.graph)));
    BuildOptions given = kept;
    given.keep_pairs = false;
    const BuiltGraph b = build_graph(lib, given);
    CHECK(b.pairs.empty());
    CHECK(graph_json(b.graph) == graph_json(a.graph));
  }
}
