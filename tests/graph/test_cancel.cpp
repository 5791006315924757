// Cancellation of build_graph and reach::sweep through their atomic flag (BuildOptions::cancel,
// SweepOptions::cancel): a set flag stops the work between pairs and throws reach::Cancelled; an
// unset flag changes nothing.

#include <doctest/doctest.h>

#include <atomic>
#include <filesystem>

#include <switchyard/graph.hpp>
#include <switchyard/reach/sweep.hpp>

using namespace switchyard;
using namespace switchyard::graph;

namespace {
const std::filesystem::path source_dir = SWITCHYARD_SOURCE_DIR;
}

TEST_CASE("build_graph: an unset cancel flag gives the same graph, a set one throws Cancelled") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  std::atomic<bool> cancel{false};
  BuildOptions o = BuildOptions::from(lib.analysis);
  o.cancel = &cancel;
  CHECK(graph_json(build_graph(lib, o).graph) == graph_json(build_graph(lib).graph));
  cancel = true;
  CHECK_THROWS_AS(build_graph(lib, o), reach::Cancelled);
}

TEST_CASE("build_graph: a flag set while pairs run stops before the remaining pairs") {
  const ModeLibrary lib = synthetic_library(30, 7);
  std::atomic<bool> cancel{false};
  std::atomic<std::size_t> last_done{0};
  BuildOptions o = BuildOptions::from(lib.analysis);
  o.cancel = &cancel;
  o.progress = [&](std::size_t done, std::size_t) {
    last_done = done;
    if (done >= 10) cancel = true;
  };
  CHECK_THROWS_AS(build_graph(lib, o), reach::Cancelled);
  // Pairs already running finish (at most one block per worker thread), then nothing starts.
  CHECK(last_done.load() < 30 * 30 / 2);
}

TEST_CASE("sweep: a set cancel flag throws Cancelled") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  const auto& from = lib.modes[lib.index_of("cruise")];
  const auto& to = lib.modes[lib.index_of("fast")];
  const reach::ModeTube tube = reach::mode_tube(from, lib.analysis.tube);
  std::atomic<bool> cancel{true};
  reach::SweepOptions so;
  so.points = {50};
  so.progress = false;
  CHECK(reach::sweep(from, to, tube, so).total == 2500);
  so.cancel = &cancel;
  CHECK_THROWS_AS(reach::sweep(from, to, tube, so), reach::Cancelled);
}
