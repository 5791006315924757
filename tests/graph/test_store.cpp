// The result store: its encodings are exact and refuse bytes they did not write, its keys see
// every field of a mode but not its name, and a build through it (even with every mode's hash
// colliding) gives the graph of build_graph bit for bit. The command-line side (kill -9,
// corrupt and foreign files, concurrent runs) is tests/apps/store_cli.py.

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include <switchyard/graph.hpp>
#include <switchyard/graph/result_store.hpp>
#include <switchyard/graph/store_codec.hpp>
#include <switchyard/graph/assumption1.hpp>
#include <switchyard/graph/store_session.hpp>
#include <switchyard/graph/stored_build.hpp>

using namespace switchyard;
using namespace switchyard::graph;

namespace {

const std::filesystem::path source_dir = SWITCHYARD_SOURCE_DIR;
const TextMap same = [](std::string_view s) { return std::string(s); };

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same_bits(a(i), b(i))) return false;
  return true;
}
bool same_box(const Box& a, const Box& b) {
  return same_bits(a.lower(), b.lower()) && same_bits(a.upper(), b.upper()) && a.boundary() == b.boundary();
}
bool same_opt_box(const std::optional<Box>& a, const std::optional<Box>& b) {
  return a.has_value() == b.has_value() && (!a || same_box(*a, *b));
}
void check_same(const reach::PairAnalysis& a, const reach::PairAnalysis& b) {
  CHECK(a.verdict == b.verdict);
  CHECK(a.shape == b.shape);
  CHECK(same_opt_box(a.from_refs, b.from_refs));
  CHECK(same_opt_box(a.to_refs, b.to_refs));
  REQUIRE(a.largest_product.has_value() == b.largest_product.has_value());
  if (a.largest_product) {
    CHECK(same_box(a.largest_product->first, b.largest_product->first));
    CHECK(same_box(a.largest_product->second, b.largest_product->second));
  }
  CHECK(same_bits(a.entry_lower, b.entry_lower));
  CHECK(same_bits(a.entry_upper, b.entry_upper));
  CHECK(a.inside_at_t_star == b.inside_at_t_star);
  CHECK(a.reason == b.reason);
  REQUIRE(a.witness.has_value() == b.witness.has_value());
  if (a.witness) CHECK(same_bits(*a.witness, *b.witness));
}

std::string json_text(const ConsistentGraph& g) {
  std::ostringstream s;
  write_graph_json(g, s);
  return s.str();
}

struct TempStore {
  std::filesystem::path path;
  explicit TempStore(const std::string& name) : path(std::filesystem::temp_directory_path() / name) { clear(); }
  ~TempStore() { clear(); }
  void clear() const {
    for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + s);
  }
};

}  // namespace

TEST_CASE("encode_pair_analysis / decode_pair_analysis keep every field bit for bit") {
  reach::PairAnalysis p;
  p.verdict = reach::Consistency::Consistent;
  p.shape = reach::ProductShape::NotProduct;
  const double inf = std::numeric_limits<double>::infinity();
  p.from_refs = Box(Eigen::Vector2d(-0.0, -inf), Eigen::Vector2d(0.1 + 0.2, inf), Boundary::Open);
  p.to_refs = Box(Eigen::VectorXd::Constant(1, 5e-324), Eigen::VectorXd::Constant(1, 1.0 / 3.0));
  p.largest_product = std::pair{Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)),
                                Box(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 3.0), Boundary::Open)};
  p.entry_lower = std::nextafter(1.0, 2.0);
  p.entry_upper = inf;
  p.inside_at_t_star = false;
  p.reason = "a reason with \"quotes\", a \x1e" "F\x1f placeholder and UTF-8: \xc3\xa9";
  p.witness = Eigen::Vector3d(1e-300, -2.5, 7.0);
  check_same(decode_pair_analysis(encode_pair_analysis(p, same), same), p);
  reach::PairAnalysis empty;  // no optional fields
  check_same(decode_pair_analysis(encode_pair_analysis(empty, same), same), empty);

  SUBCASE("every truncation and a trailing byte are refused") {
    const std::string bytes = encode_pair_analysis(p, same);
    for (std::size_t n = 0; n < bytes.size(); ++n) CHECK_THROWS_AS(decode_pair_analysis(bytes.substr(0, n), same), StoreFormatError);
    CHECK_THROWS_AS(decode_pair_analysis(bytes + "x", same), StoreFormatError);
    CHECK_THROWS_AS(decode_pair_analysis("swtube1" + bytes.substr(7), same), StoreFormatError);
  }
}

TEST_CASE("a decoded tube gives the same pair analyses, bit for bit") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  const BuildOptions o = BuildOptions::from(lib.analysis);
  for (const auto& from : lib.modes) {
    const reach::ModeTube tube = reach::mode_tube(from, o.tube);
    const std::string bytes = encode_mode_tube(tube);
    const reach::ModeTube back = decode_mode_tube(bytes, from.name);
    CHECK(encode_mode_tube(back) == bytes);
    for (const auto& to : lib.modes) {
      CAPTURE(from.name);
      CAPTURE(to.name);
      check_same(reach::analyse_pair(from, to, back, o.pair), reach::analyse_pair(from, to, tube, o.pair));
    }
    for (std::size_t n = 0; n < bytes.size(); n += 97) CHECK_THROWS_AS(decode_mode_tube(bytes.substr(0, n), from.name), StoreFormatError);
  }
}

TEST_CASE("the canonical bytes of a mode see every field but its name") {
  const ModeLibrary lib = load_library(source_dir / "examples/three-modes.toml");
  const reach::SetpointMode& m = lib.modes[0];
  const std::string bytes = mode_canonical_bytes(m);
  reach::SetpointMode renamed = m;
  renamed.name = "another_name";
  for (auto& s : renamed.state_names) s += "_x";
  CHECK(mode_canonical_bytes(renamed) == bytes);
  auto differs = [&](auto&& edit) {
    reach::SetpointMode e = m;
    edit(e);
    return mode_canonical_bytes(e) != bytes;
  };
  CHECK(differs([](reach::SetpointMode& e) { e.equilibrium_offset(0) = std::nextafter(e.equilibrium_offset(0), 1.0); }));
  CHECK(differs([](reach::SetpointMode& e) { e.equilibrium_map(0, 0) += 1; }));
  CHECK(differs([](reach::SetpointMode& e) { e.dynamics.A(0, 0) = std::nextafter(e.dynamics.A(0, 0), 1.0); }));
  CHECK(differs([](reach::SetpointMode& e) { e.dynamics.B(0, 0) += 1; }));
  CHECK(differs([](reach::SetpointMode& e) { e.initial_shift(0, 0) += 1; }));
  CHECK(differs([](reach::SetpointMode& e) { e.references = Box(e.references.lower(), e.references.upper(), Boundary::Open); }));
  CHECK(differs([](reach::SetpointMode& e) { e.state_names[0].clear(); }));
  CHECK(differs([](reach::SetpointMode& e) { e.dynamics.disturbance.clear(); }));
  CHECK(differs([](reach::SetpointMode& e) { e.constraints = ProductSet(e.state_dim()); }));
  CHECK(differs([](reach::SetpointMode& e) { e.initial_base = ProductSet(e.state_dim()); }));
  BuildOptions a, b;
  b.tube.step = std::nextafter(a.tube.step, 1.0);
  CHECK(settings_canonical_bytes(a, "x") != settings_canonical_bytes(b, "x"));
  CHECK(settings_canonical_bytes(a, "x") != settings_canonical_bytes(a, "y"));
  b = a;
  b.pair.keep_table = !a.pair.keep_table;  // decides caching only
  CHECK(settings_canonical_bytes(a, "x") == settings_canonical_bytes(b, "x"));
}

TEST_CASE("a build through the store is build_graph's, also when every hash collides") {
  const ModeLibrary lib = synthetic_library(7, 4);
  const BuildOptions o = BuildOptions::from(lib.analysis);
  const std::string expected = json_text(build_graph(lib, o).graph);
  for (int bits : {64, 0}) {
    CAPTURE(bits);
    TempStore t(fmt::format("switchyard-test-store-{}.sqlite", bits));
    ResultStore::Options so;
    so.hash_bits = bits;
    {
      ResultStore store(t.path, so);
      const StoredBuild cold = build_graph_with_store(lib, o, store, "lib");
      CHECK(cold.stats.pairs_computed == 49);
      CHECK(cold.stats.tubes_computed == 7);
      CHECK(json_text(cold.built.graph) == expected);
    }
    // Reordered and renamed: nothing computed, the same graph under the new names and order.
    ModeLibrary shuffled = lib;
    std::reverse(shuffled.modes.begin(), shuffled.modes.end());
    for (auto& m : shuffled.modes) m.name += "_r";
    ResultStore store(t.path, so);
    const StoredBuild warm = build_graph_with_store(shuffled, o, store, "lib");
    CHECK(warm.stats.pairs_computed == 0);
    CHECK(warm.stats.tubes_computed == 0);
    CHECK(json_text(warm.built.graph) == json_text(build_graph(shuffled, o).graph));
    // A duplicated mode (same content, another name) shares its rows.
    ModeLibrary dup = lib;
    dup.modes.push_back(lib.modes[2]);
    dup.modes.back().name = "copy_of_2";
    const StoredBuild d = build_graph_with_store(dup, o, store, "dup");
    CHECK(d.stats.pairs_computed == 0);
    CHECK(json_text(d.built.graph) == json_text(build_graph(dup, o).graph));
    const StoreInfo info = store.info(true);
    CHECK(info.modes == 7);
    CHECK(info.pairs == 49);
    CHECK(info.unreachable_pairs == 0);
  }
}

TEST_CASE("gc deletes exactly the rows no root reaches") {
  const ModeLibrary lib = synthetic_library(5, 2);
  const BuildOptions o = BuildOptions::from(lib.analysis);
  TempStore t("switchyard-test-store-gc.sqlite");
  ResultStore store(t.path, {});
  (void)build_graph_with_store(lib, o, store, "lib");
  ModeLibrary smaller = lib;
  smaller.modes.pop_back();
  (void)build_graph_with_store(smaller, o, store, "lib");  // replaces the root "lib"
  StoreInfo before = store.info(false);
  CHECK(before.unreachable_pairs == 9);  // the row and the column of the mode dropped
  CHECK(before.unreachable_tubes == 1);
  CHECK(before.unreachable_modes == 1);
  const GcResult g = store.gc();
  CHECK(g.pairs == 9);
  CHECK(g.tubes == 1);
  CHECK(g.modes == 1);
  const StoreInfo after = store.info(true);
  CHECK(after.pairs == 16);
  CHECK(build_graph_with_store(smaller, o, store, "lib").stats.pairs_computed == 0);
}

TEST_CASE("a StoreSession whose rows are computed elsewhere gives build_graph's graph and the rows build_graph_with_store writes") {
  ModeLibrary lib = synthetic_library(6, 3);
  lib.modes.push_back(lib.modes[1]);
  lib.modes.back().name = "copy_of_1";
  const std::size_t n = lib.modes.size();
  const BuildOptions o = BuildOptions::from(lib.analysis);
  const std::string expected = json_text(build_graph(lib, o).graph);
  TempStore t("switchyard-test-store-session.sqlite"), t_ref("switchyard-test-store-session-ref.sqlite");
  {
    ResultStore store(t.path, {});
    StoreSession session(lib, o, store);
    REQUIRE(session.rows().size() == 6);  // the copy shares the rows of mode 1
    CHECK(session.representative(6) == 1);
    // As a worker does it (graph_mpi.cpp): its own placeholder modes, the rows in reverse order.
    const PlaceholderModes worker = placeholder_modes(lib);
    for (std::size_t r = session.rows().size(); r-- > 0;) {
      const StoreSession::Row& row = session.rows()[r];
      CHECK(row.targets.size() == 6);
      CHECK(session.take_stored_tube(r).empty());
      const reach::ModeTube tube = reach::mode_tube(worker.sources[row.from], o.tube);
      session.put_tube(row.from, encode_mode_tube(tube));
      for (std::size_t j : row.targets) session.put_pair(row.from, j, analyse_stored_pair(worker, row.from, j, tube, o.pair));
    }
    std::vector<reach::InvarianceResult> assumption1(n);
    for (std::size_t i = 0; i < n; ++i)
      if (session.representative(i) == i) assumption1[i] = mode_assumption1(lib.modes[i], o.tube, nullptr);
    const StoredBuild b = session.finish("lib", std::move(assumption1));
    CHECK(b.stats.pairs_computed == 36);
    CHECK(b.stats.tubes_computed == 6);
    CHECK(json_text(b.built.graph) == expected);
  }
  ResultStore store(t.path, {});
  const StoredBuild warm = build_graph_with_store(lib, o, store, "lib");
  CHECK(warm.stats.pairs_computed == 0);
  CHECK(warm.stats.tubes_computed == 0);
  CHECK(json_text(warm.built.graph) == expected);
  // The same bytes as a store that build_graph_with_store filled.
  ResultStore ref(t_ref.path, {});
  (void)build_graph_with_store(lib, o, ref, "lib");
  std::vector<std::string> canonical;
  for (const auto& m : lib.modes) canonical.push_back(mode_canonical_bytes(m));
  const std::string settings = settings_canonical_bytes(o, analysis_code_version());
  const std::vector<StoreId> ids = store.mode_ids(canonical), ref_ids = ref.mode_ids(canonical);
  const StoreId s = store.settings_id(settings), s_ref = ref.settings_id(settings);
  for (std::size_t i = 0; i < 6; ++i) CHECK(store.tube(s, ids[i]) == ref.tube(s_ref, ref_ids[i]));
  auto by_pair = [](std::vector<StoredPair> pairs, const std::vector<StoreId>& id) {
    std::map<std::pair<std::size_t, std::size_t>, std::string> out;
    auto index = [&](StoreId x) { return static_cast<std::size_t>(std::find(id.begin(), id.end(), x) - id.begin()); };
    for (StoredPair& p : pairs) out[{index(p.from), index(p.to)}] = std::move(p.bytes);
    return out;
  };
  const auto pairs = by_pair(store.pairs(s, ids), ids);
  CHECK(pairs.size() == 36);
  CHECK(pairs == by_pair(ref.pairs(s_ref, ref_ids), ref_ids));
}

TEST_CASE("StoreSession::finish refuses a session whose missing pairs were not all put") {
  const ModeLibrary lib = synthetic_library(3, 1);
  const BuildOptions o = BuildOptions::from(lib.analysis);
  TempStore t("switchyard-test-store-session-missing.sqlite");
  ResultStore store(t.path, {});
  StoreSession session(lib, o, store);
  CHECK_THROWS_AS(session.finish("lib", std::vector<reach::InvarianceResult>(3)), std::logic_error);
}
