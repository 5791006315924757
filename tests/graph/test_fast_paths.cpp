// Every fast path of the pair engine against its general path, bit for bit, on real libraries
// (synthetic ones, the example, the helicopter): EntryScanner against scan_point, block
// skipping on and off, the equilibrium filter and box_may_enter against the full grid. The
// switches are reach's internal FastPaths (reach/src/fast_paths.hpp); each is on in production.
#include <doctest/doctest.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <switchyard/graph.hpp>

#include "../../reach/src/fast_paths.hpp"
#include "../../reach/src/pair_table.hpp"
#include "../../reach/src/point_scan.hpp"

using namespace switchyard;
using namespace switchyard::graph;
namespace rd = switchyard::reach::detail;

namespace {

const std::filesystem::path source_dir = SWITCHYARD_SOURCE_DIR;

std::string exact(double x) { return fmt::format("{:a}", x); }

std::string exact(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index l = 0; l < v.size(); ++l) s += exact(v(l)) + (l + 1 < v.size() ? " " : "");
  return s + "]";
}

std::string exact(const std::optional<Box>& b) {
  if (!b) return "none";
  return exact(b->lower()) + exact(b->upper()) + (b->boundary() == Boundary::Open ? "open" : "closed");
}

// Every field of a pair's result, with exact (hexadecimal) numbers: equal strings, equal results.
std::string exact(const reach::PairAnalysis& p) {
  std::string s = fmt::format("verdict {} shape {} ", static_cast<int>(p.verdict), static_cast<int>(p.shape));
  s += "from " + exact(p.from_refs) + " to " + exact(p.to_refs);
  if (p.largest_product) s += " largest " + exact(p.largest_product->first) + exact(p.largest_product->second);
  s += " entry " + exact(p.entry_lower) + " " + exact(p.entry_upper) + (p.inside_at_t_star ? " inside" : " not-inside");
  s += " witness " + (p.witness ? exact(*p.witness) : std::string("none"));
  return s + " reason " + p.reason;
}

// analyse_pair of every ordered pair of the library, with fresh tubes (no cache carries over
// from another setting of the switches).
std::vector<std::string> all_pairs(const ModeLibrary& lib, const rd::FastPaths& paths) {
  const rd::FastPathsScope scope(paths);
  const BuildOptions o = BuildOptions::from(lib.analysis);
  std::vector<std::string> out;
  for (const auto& from : lib.modes) {
    const reach::ModeTube tube = reach::mode_tube(from, o.tube);
    for (const auto& to : lib.modes) out.push_back(from.name + " -> " + to.name + ": " + exact(reach::analyse_pair(from, to, tube, o.pair)));
  }
  return out;
}

struct Case {
  const char* name;
  rd::FastPaths paths;
};
const Case each_off[] = {
    {"scan_point for every grid point", {.entry_scanner = false}},
    {"no block skipping", {.block_skipping = false}},
    {"no box_may_enter prefilter", {.box_prefilter = false}},
    {"no equilibrium filter", {.equilibrium_filter = false}},
    {"every fast path off", {false, false, false, false}},
};
const Case all_off[] = {{"every fast path off", {false, false, false, false}}};

template <std::size_t N>
void check_switches(const ModeLibrary& lib, const Case (&cases)[N]) {
  const std::vector<std::string> fast = all_pairs(lib, {});
  for (const Case& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    const std::vector<std::string> general = all_pairs(lib, c.paths);
    REQUIRE(general.size() == fast.size());
    for (std::size_t k = 0; k < fast.size(); ++k) CHECK(general[k] == fast[k]);
  }
}

double capped_uniform(std::mt19937_64& rng, double lo, double hi) {
  lo = std::max(lo, -100.0);
  hi = std::min(hi, 100.0);
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Eigen::VectorXd random_in(const Box& b, std::mt19937_64& rng) {
  Eigen::VectorXd r(b.dim());
  for (Eigen::Index l = 0; l < b.dim(); ++l) r(l) = capped_uniform(rng, b.lower()(l), b.upper()(l));
  return r;
}

struct ScanCounts {
  std::size_t entered = 0, not_entered = 0;
};

// EntryScanner::entered against scan_point (with the same x_fail, and finding x_fail itself),
// block skipping on and off, at random points of R_i x R_j and two horizons.
void check_entry_scanner(const reach::SetpointMode& from, const reach::SetpointMode& to, const reach::ModeTube& tube,
                         std::mt19937_64& rng, ScanCounts& counts) {
  const auto table = rd::pair_table(from, to, tube);
  const rd::PairTable& T = *table;
  if (T.structural_fail || T.unsupported || T.samples < 2) return;
  const double horizons[] = {std::numeric_limits<double>::infinity(), 0.5 * T.times.back()};
  for (const bool skip : {true, false}) {
    const rd::FastPathsScope scope({.block_skipping = skip});
    RoundUpward up;
    rd::EntryScanner scanner(T);
    for (int a = 0; a < 6; ++a) {
      const Eigen::VectorXd ri = random_in(from.references, rng);
      const std::size_t xf = rd::first_x_failure(T, ri.data());
      scanner.reset(ri.data(), xf);
      for (int b = 0; b < 8; ++b) {
        const Eigen::VectorXd rj = random_in(to.references, rng);
        for (const double h : horizons) {
          const bool got = scanner.entered(rj.data(), h);
          const bool with_x_fail = rd::scan_point(T, ri.data(), rj.data(), h, {&xf, false}).entered;
          const bool general = rd::scan_point(T, ri.data(), rj.data(), h).entered;
          CHECK(got == with_x_fail);
          CHECK(got == general);
          ++(got ? counts.entered : counts.not_entered);
        }
      }
    }
  }
}

ModeLibrary helicopter() { return load_library(source_dir / "apps/helicopter/helicopter.toml"); }
ModeLibrary example() { return load_library(source_dir / "examples/three-modes.toml"); }

}  // namespace

TEST_CASE("fast paths: analyse_pair gives the same results, bit for bit, with each fast path off") {
  SUBCASE("synthetic libraries") {
    check_switches(synthetic_library(16, 3), each_off);
    check_switches(synthetic_library(12, 8), each_off);
  }
  SUBCASE("examples/three-modes.toml") { check_switches(example(), each_off); }
  // (its tubes are long: every switch at once here, each on its own in the long suite)
  SUBCASE("helicopter") { check_switches(helicopter(), all_off); }
}

TEST_CASE("fast paths: the helicopter's pairs with each fast path off" * doctest::test_suite("long")) {
  check_switches(helicopter(), each_off);
}

TEST_CASE("fast paths: EntryScanner enters where scan_point does, with block skipping on and off") {
  std::mt19937_64 rng(11);
  ScanCounts counts;
  for (const ModeLibrary& lib : {synthetic_library(16, 3), synthetic_library(12, 8), example()}) {
    const BuildOptions o = BuildOptions::from(lib.analysis);
    for (const auto& from : lib.modes) {
      const reach::ModeTube tube = reach::mode_tube(from, o.tube);
      for (const auto& to : lib.modes) {
        CAPTURE(from.name);
        CAPTURE(to.name);
        check_entry_scanner(from, to, tube, rng, counts);
      }
    }
  }
  // Both answers occur (the comparison is not vacuous).
  CHECK(counts.entered > 100);
  CHECK(counts.not_entered > 100);
}
