// The hold case of issue 16 (tests/apps/hold-tight.toml): an "unknown" that names its limiting
// coordinate and margin, and whose hint is right; explanations in the graph's JSON.

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include <switchyard/graph.hpp>

using namespace switchyard;
using namespace switchyard::graph;

namespace {
const std::filesystem::path source_dir = SWITCHYARD_SOURCE_DIR;
}

TEST_CASE("hold case: the unknown names X_hold's v bound, its segment and margin, and a finer step decides it") {
  const ModeLibrary lib = load_library(source_dir / "tests/apps/hold-tight.toml");
  const BuiltGraph built = build_graph(lib);
  const Rejection* r = built.graph.rejection(0, 1);  // hold -> cruise
  REQUIRE(r != nullptr);
  CHECK(r->kind == RejectionKind::Unknown);
  const reach::Explanation& e = r->explanation;
  CHECK(e.set == reach::DecidingSet::X_from);
  CHECK(e.coordinate == 1);  // v
  CHECK(e.inequality == "v <= 4.05 (X_hold)");
  CHECK(e.time_lower == 0.0);
  CHECK(e.time_upper == doctest::Approx(lib.analysis.tube.step));
  // The true |v| of every trajectory from the ball of radius 4 is at most 4 (its v-extent at
  // t = 0; ‖e_vᵀ e^{At}‖ is non-increasing for this A, and w's share is far smaller), so the true
  // margin is 0.05: the approximation's is negative and the difference is the enclosure's.
  CHECK(e.margin < 0);
  CHECK(e.margin > -0.1);
  CHECK(e.hint == reach::Hint::FinerStep);
  // The hint is right: with step 0.02 the same pair is a transition, limited by the same bound
  // with a margin in (0, 0.05].
  BuildOptions finer = BuildOptions::from(lib.analysis);
  finer.tube.step = 0.02;
  const BuiltGraph fine = build_graph(lib, finer);
  const Transition* t = fine.graph.transition(0, 1);
  REQUIRE(t != nullptr);
  CHECK(t->explanation.set == reach::DecidingSet::X_from);
  CHECK(t->explanation.coordinate == 1);
  CHECK(t->explanation.margin > 0);
  CHECK(t->explanation.margin <= 0.05);
}

TEST_CASE("graph JSON: every transition and rejection carries its explanation") {
  const ModeLibrary lib = load_library(source_dir / "tests/apps/hold-tight.toml");
  const BuiltGraph built = build_graph(lib);
  const auto j = nlohmann::json::parse(graph_json(built.graph));
  for (const char* key : {"transitions", "rejected"})
    for (const auto& x : j[key]) {
      REQUIRE(x.contains("explanation"));
      const auto& e = x["explanation"];
      for (const char* f : {"set", "inequality", "coordinate", "face", "from_ref", "to_ref", "time", "forever", "margin",
                            "cover_loss", "hint"})
        CHECK(e.contains(f));
    }
  bool found = false;
  for (const auto& x : j["rejected"])
    if (x["from"] == "hold" && x["to"] == "cruise") {
      found = true;
      CHECK(x["explanation"]["set"] == "X_from");
      CHECK(x["explanation"]["coordinate"] == 1);
      CHECK(x["explanation"]["hint"] == "finer-step");
      CHECK(x["explanation"]["margin"].get<double>() == built.graph.rejection(0, 1)->explanation.margin);
    }
  CHECK(found);
}

TEST_CASE("exports: a self-transition's exit and entry submodes have distinct names in JSON and DOT") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  const BuiltGraph built = build_graph(lib);
  const ConsistentGraph& g = built.graph;
  const Transition* self = g.transition(1, 1);  // cruise -> cruise
  REQUIRE(self != nullptr);
  const auto t = static_cast<std::size_t>(self - g.transitions.data());
  CHECK(g.submode_name(2 * t) == "cruise^cruise-cruise");
  CHECK(g.submode_name(2 * t + 1) == "cruise^cruise-cruise'");
  // Other transitions keep the paper's names, unprimed.
  const Transition* hc = g.transition(0, 1);
  REQUIRE(hc != nullptr);
  const auto u = static_cast<std::size_t>(hc - g.transitions.data());
  CHECK(g.submode_name(2 * u + 1) == "cruise^hold-cruise");
  // JSON: every submode name once; every link names submodes that exist, each exactly once.
  const auto j = nlohmann::json::parse(graph_json(g));
  std::set<std::string> names;
  for (const auto& s : j["submodes"]) CHECK(names.insert(s["name"].get<std::string>()).second);
  CHECK(names.size() == g.submode_count());
  for (const auto& l : j["links"]) {
    CHECK(names.count(l["from"].get<std::string>()) == 1);
    CHECK(names.count(l["to"].get<std::string>()) == 1);
  }
  for (const auto& x : j["transitions"]) CHECK(x["exit_submode"] != x["entry_submode"]);
  // DOT: one node statement per submode, each name once.
  const std::string dot = graph_dot(g);
  std::set<std::string> nodes;
  std::size_t pos = 0;
  while ((pos = dot.find("\n    \"", pos)) != std::string::npos) {
    const std::size_t start = pos + 6, end = dot.find("\";\n", start);
    const std::string line = dot.substr(start, dot.find('\n', start) - start);
    if (end != std::string::npos && line.find("[label") == std::string::npos) CHECK(nodes.insert(dot.substr(start, end - start)).second);
    pos = start;
  }
  CHECK(nodes == names);
}
