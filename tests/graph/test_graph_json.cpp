// The graph JSON writer (graph/src/export.cpp) spells out nlohmann's dump(2) layout by hand and
// writes its numbers with nlohmann's own digits. The independent oracle: nlohmann itself, which
// parses the text into an ordered document and dumps it again; the text must come back byte for
// byte (the layout, the escapes and every number's digits are then those of dump(2)).

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include <switchyard/graph.hpp>

using namespace switchyard;
using namespace switchyard::graph;

namespace {

const std::filesystem::path source_dir = SWITCHYARD_SOURCE_DIR;

std::string redumped(const std::string& text) { return nlohmann::ordered_json::parse(text).dump(2); }

}  // namespace

TEST_CASE("graph JSON: the direct writer's text is dump(2) of its own parse") {
  for (const char* file : {"tests/apps/hold-tight.toml", "examples/three-modes.toml"}) {
    CAPTURE(file);
    const std::string text = graph_json(build_graph(load_library(source_dir / file)).graph);
    REQUIRE(!text.empty());
    CHECK(redumped(text) + "\n" == text);
  }
  const std::string synth = graph_json(build_graph(synthetic_library(12, 3)).graph);
  CHECK(redumped(synth) + "\n" == synth);
}

TEST_CASE("graph JSON: explanation_json is dump(2) for every kind of field") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  reach::Explanation e;  // every field at its default: nulls and empty texts
  CHECK(redumped(explanation_json(e)) == explanation_json(e));
  e.set = reach::DecidingSet::X_from;
  e.inequality = "v <= 4.05 (X_\"hold\")\t\\";  // characters that need escapes
  e.coordinate = 1;
  e.face = 12;
  e.from_ref_lower = {1.0, -0.1, 1e-300, 5e20};
  e.from_ref_upper = {2.0, inf, -0.0, 1.0 / 3.0};
  e.to_ref_lower = {};
  e.to_ref_upper = {nan};
  e.time_lower = 0.0;
  e.time_upper = 0.05;
  e.margin = -0.0323;
  e.cover_loss = 1.0 / std::cos(3.141592653589793 / 16) - 1;
  e.hint = reach::Hint::FinerStep;
  CHECK(redumped(explanation_json(e)) == explanation_json(e));
  e.time_lower = inf;  // forever: time is null
  e.from_ref_lower.clear();
  e.from_ref_upper.clear();
  CHECK(redumped(explanation_json(e)) == explanation_json(e));
  const auto j = nlohmann::json::parse(explanation_json(e));
  CHECK(j["forever"] == true);
  CHECK(j["time"].is_null());
  CHECK(j["from_ref"].is_null());
  CHECK(j["to_ref"]["lower"].empty());
  CHECK(j["to_ref"]["upper"][0].is_null());
}
