// Mode library files: the example loads with the values it states, save/load round-trips
// bit for bit, and every file of the bad-input corpus gives its message.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <switchyard/graph.hpp>

using namespace switchyard;
using namespace switchyard::graph;

namespace {

const std::filesystem::path source_dir = SWITCHYARD_SOURCE_DIR;

bool same(const ProductSet& a, const ProductSet& b) {
  if (a.dim() != b.dim() || a.blocks().size() != b.blocks().size()) return false;
  for (std::size_t k = 0; k < a.blocks().size(); ++k) {
    const auto& x = a.blocks()[k];
    const auto& y = b.blocks()[k];
    if (x.coords != y.coords || x.set.index() != y.set.index()) return false;
    bool eq = std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          const T& t = std::get<T>(y.set);
          if constexpr (std::is_same_v<T, Box>) return s.lower() == t.lower() && s.upper() == t.upper() && s.boundary() == t.boundary();
          if constexpr (std::is_same_v<T, Ball>) return s.center() == t.center() && s.radius() == t.radius() && s.boundary() == t.boundary();
          if constexpr (std::is_same_v<T, Zonotope>) return s.center() == t.center() && s.generators() == t.generators();
          if constexpr (std::is_same_v<T, HPolytope>) return s.A() == t.A() && s.b() == t.b() && s.boundary() == t.boundary();
        },
        x.set);
    if (!eq) return false;
  }
  return true;
}

void check_same(const ModeLibrary& a, const ModeLibrary& b) {
  CHECK(a.name == b.name);
  CHECK(a.states == b.states);
  CHECK(a.analysis.tube.step == b.analysis.tube.step);
  CHECK(a.analysis.tube.horizon == b.analysis.tube.horizon);
  CHECK(a.analysis.product_cover == b.analysis.product_cover);
  REQUIRE(a.modes.size() == b.modes.size());
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    const auto& x = a.modes[i];
    const auto& y = b.modes[i];
    CAPTURE(x.name);
    CHECK(x.name == y.name);
    CHECK(x.tracked == y.tracked);
    CHECK(x.references.lower() == y.references.lower());
    CHECK(x.references.upper() == y.references.upper());
    CHECK(x.equilibrium_offset == y.equilibrium_offset);
    CHECK(x.equilibrium_map == y.equilibrium_map);
    CHECK(x.dynamics.A == y.dynamics.A);
    CHECK(x.dynamics.B == y.dynamics.B);
    REQUIRE(x.dynamics.disturbance.size() == y.dynamics.disturbance.size());
    for (std::size_t k = 0; k < x.dynamics.disturbance.size(); ++k) {
      CHECK(x.dynamics.disturbance[k].until == y.dynamics.disturbance[k].until);
      CHECK(x.dynamics.disturbance[k].set.center() == y.dynamics.disturbance[k].set.center());
      CHECK(x.dynamics.disturbance[k].set.generators() == y.dynamics.disturbance[k].set.generators());
    }
    CHECK(x.initial_shift == y.initial_shift);
    CHECK(same(x.initial_base, y.initial_base));
    CHECK(same(x.constraints, y.constraints));
  }
}

}  // namespace

TEST_CASE("the example library loads with the values it states") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  CHECK(lib.mode_names() == std::vector<std::string>{"hold", "cruise", "fast"});
  CHECK(lib.states == std::vector<std::string>{"p", "v"});
  CHECK(lib.analysis.tube.horizon == 60.0);
  const auto& hold = lib.modes[0];
  CHECK(hold.references.lower()(0) == -std::numeric_limits<double>::infinity());
  CHECK(hold.tracked == std::vector<Eigen::Index>{0, 1});
  CHECK(hold.initial_shift == hold.equilibrium_map);
  REQUIRE(hold.initial_base.blocks().size() == 1);
  CHECK(std::get<Ball>(hold.initial_base.blocks()[0].set).radius() == 4.0);
  const auto& cruise = lib.modes[1];
  CHECK(cruise.tracked == std::vector<Eigen::Index>{1});
  CHECK(cruise.initial_shift.isZero(0.0));
  REQUIRE(cruise.dynamics.disturbance.size() == 2);
  CHECK(cruise.dynamics.disturbance[0].until == 2.0);
  CHECK(cruise.dynamics.disturbance[0].set.generators()(0, 0) == doctest::Approx(0.1));  // box [-0.1, 0.1]
  CHECK(std::isinf(cruise.dynamics.disturbance[1].until));
  CHECK(std::holds_alternative<HPolytope>(cruise.constraints.blocks()[0].set));
  CHECK(lib.index_of("fast") == 2);
  CHECK_THROWS_WITH_AS(lib.index_of("hover"), doctest::Contains("hold, cruise, fast"), std::invalid_argument);
}

TEST_CASE("save_library and load_library round-trip exactly") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  const std::string text = library_to_toml(lib);
  const ModeLibrary again = load_library_from_string(text, "roundtrip.toml");
  check_same(lib, again);
  CHECK(library_to_toml(again) == text);

  const ModeLibrary synth = synthetic_library(40, 11);
  const ModeLibrary synth2 = load_library_from_string(library_to_toml(synth), "synth.toml");
  check_same(synth, synth2);

  // save_library writes through a temporary file and leaves nothing else behind.
  const auto dir = std::filesystem::temp_directory_path() / "switchyard_graph_test_save";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  save_library(synth, dir / "lib.toml");
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  CHECK(files == 1);
  check_same(synth, load_library(dir / "lib.toml"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("save_library refuses a library that could not be loaded back") {
  ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  lib.modes[1].name = "hold";
  CHECK_THROWS_AS(library_to_toml(lib), std::invalid_argument);
  lib.modes[1].name = "bad name";
  CHECK_THROWS_AS(library_to_toml(lib), std::invalid_argument);
  lib.modes[1].name = "cruise";
  lib.modes[1].dynamics.A(0, 0) = 1.0;  // not Hurwitz: reach::validate throws
  CHECK_THROWS_AS(library_to_toml(lib), std::invalid_argument);
  const auto dir = std::filesystem::temp_directory_path() / "switchyard_graph_test_refuse";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  CHECK_THROWS_AS(save_library(lib, dir / "lib.toml"), std::invalid_argument);
  CHECK(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

TEST_CASE("every file of the bad-input corpus fails with its message, naming file, line and field") {
  std::size_t count = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_dir / "tests/apps/bad")) {
    if (e.path().extension() != ".toml") continue;
    ++count;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    REQUIRE(first.rfind("# expect: ", 0) == 0);
    const std::string expected = e.path().string() + first.substr(10);
    CAPTURE(e.path());
    try {
      (void)load_library(e.path());
      FAIL("loaded a bad file");
    } catch (const LoadError& err) {
      CHECK(std::string(err.what()) == expected);
      CHECK(err.line() > 0);
      CHECK_FALSE(err.field().empty());
    }
  }
  CHECK(count >= 30);
}

TEST_CASE("LoadError fields") {
  try {
    (void)load_library_from_string("format = 1\nstates = [\"p\"]\n[[mode]]\nname = 3\n", "x.toml");
    FAIL("no error");
  } catch (const LoadError& e) {
    CHECK(e.file() == "x.toml");
    CHECK(e.line() == 4);
    CHECK(e.column() == 8);
    CHECK(e.field() == "mode[0].name");
    CHECK(std::string(e.what()) == "x.toml:4:8: mode[0].name: expected a string, found an integer");
  }
  CHECK_THROWS_AS(load_library("/nonexistent/lib.toml"), LoadError);
}

TEST_CASE("inputs found by the fuzz target load or fail with a LoadError") {
  std::size_t count = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_dir / "graph/fuzz/regressions")) {
    ++count;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    CAPTURE(e.path());
    CHECK_THROWS_AS((void)load_library_from_string(text.str(), "regression.toml"), LoadError);
  }
  CHECK(count >= 3);
}

TEST_CASE("a library written as plants and gains ([mode.plant]) loads to the modes of the hand-built one, and says what it computed") {
  ModeLibrary plant = load_library(source_dir / "examples/three-modes-plant.toml");
  const ModeLibrary hand = load_library(source_dir / "examples/three-modes.toml");
  REQUIRE(plant.derivations.size() == 3);
  for (const auto& m : plant.modes) {
    CAPTURE(m.name);
    const std::string& d = plant.derivations.at(m.name);
    CHECK(d.find("Hurwitz proven") != std::string::npos);
    CHECK(d.find("exact in double") != std::string::npos);
  }
  CHECK(plant.derivations.at("hold").find("[[0, 1], [-1, -2]]") != std::string::npos);
  // The same modes, bit for bit: the saved files agree once the library's own name matches.
  plant.name = hand.name;
  plant.description = hand.description;
  CHECK(library_to_toml(plant) == library_to_toml(hand));
  // Saved, the library is in error-dynamics form and loads without derivations.
  CHECK(load_library_from_string(library_to_toml(plant), "saved.toml").derivations.empty());
}

TEST_CASE("[mode.plant] with a gain that is inexact in double: the loader bounds the rounding and reports it") {
  std::ifstream in(source_dir / "examples/three-modes-plant.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  // cruise: B = 3, K = 0.1: 3 * 0.1 rounds, so A - BK = -0.30000000000000004 is not exact.
  const std::string from = "B = [[0.0], [1.0]]\nK = [[0.0, 1.0]]";
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), "B = [[0.0], [3.0]]\nK = [[0.0, 0.1]]");
  const ModeLibrary lib = load_library_from_string(text, "inexact.toml");
  const std::string& d = lib.derivations.at("cruise");
  CHECK(d.find("rounding: A - BK inexact in double") != std::string::npos);
  CHECK(d.find("remainder fixed point after") != std::string::npos);
  const auto& cruise = lib.modes[lib.index_of("cruise")];
  CHECK(cruise.dynamics.B.cols() == 2);  // the plant's w and the rounding
  // The saved library keeps the rounding column and loads back the same.
  CHECK(library_to_toml(load_library_from_string(library_to_toml(lib), "saved.toml")) == library_to_toml(lib));
}
