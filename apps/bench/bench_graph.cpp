// Scale cases of the graph module (docs/graph.md has the table):
//  - graph_algorithm1/N: consistent_graph (Algorithm 1's mode and submode interconnections, the
//    N³ link step) on an N x N matrix of pair results shaped like the synthetic flight-guidance
//    library (3-D reference boxes, 10 % of the pairs products); the pair results are generated,
//    not computed by reach, so this isolates the graph module's own cost;
//  - graph_plan_query/N: one plan query (BFS, fewest switches) on that graph, random (from, to);
//  - graph_plan_query_time/N: the same with Dijkstra (least guaranteed time);
//  - graph_build_synthetic/N: build_graph end to end (reach tubes + analyse_pair + Algorithm 1)
//    on `switchyard synth --modes N`.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <random>

#include <fmt/format.h>

#include <switchyard/graph.hpp>
#include <switchyard/graph/store_codec.hpp>

namespace {

using namespace switchyard;
using namespace switchyard::graph;

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

struct Matrix {
  std::vector<std::string> names;
  std::vector<reach::PairAnalysis> pairs;
  std::vector<Box> refs;
};

/// Bands like the synthetic library's: each mode has a 3-D reference box; a pair is a product
/// with probability `density`, its boxes sub-boxes of the two modes' boxes.
Matrix make_matrix(std::size_t n, double density, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Matrix m;
  for (std::size_t i = 0; i < n; ++i) {
    m.names.push_back(fmt::format("m{}", i));
    Eigen::Vector3d lo(u(rng) * 10 - 5, u(rng) * 8 - 4, 40 + u(rng) * 30);
    Eigen::Vector3d w(0.5 + 2 * u(rng), 0.5 + 2 * u(rng), 2 + 6 * u(rng));
    m.refs.emplace_back(lo, lo + w);
  }
  auto sub = [&](const Box& b) {
    Eigen::Vector3d lo = b.lower(), hi = b.upper();
    for (int d = 0; d < 3; ++d) {
      const double a = lo(d) + (hi(d) - lo(d)) * 0.5 * u(rng), c = hi(d) - (hi(d) - lo(d)) * 0.5 * u(rng);
      lo(d) = a;
      hi(d) = c;
    }
    return Box(lo, hi);
  };
  m.pairs.resize(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      reach::PairAnalysis& p = m.pairs[i * n + j];
      if (u(rng) < density) {
        p.verdict = reach::Consistency::Consistent;
        p.shape = reach::ProductShape::Product;
        p.from_refs = sub(m.refs[i]);
        p.to_refs = sub(m.refs[j]);
        p.entry_lower = 0;
        p.entry_upper = 1 + 20 * u(rng);
      } else {
        p.verdict = reach::Consistency::NotConsistent;
        p.shape = reach::ProductShape::Empty;
        p.reason = "generated";
      }
    }
  }
  return m;
}

void graph_algorithm1(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Matrix m = make_matrix(n, 0.1, 42);
  std::size_t links = 0, transitions = 0;
  for (auto _ : state) {
    ConsistentGraph g = consistent_graph(m.names, m.pairs);
    links = g.link_count();
    transitions = g.transitions.size();
    benchmark::DoNotOptimize(g.link_targets.data());
  }
  state.counters["transitions"] = static_cast<double>(transitions);
  state.counters["links"] = static_cast<double>(links);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
BENCHMARK(graph_algorithm1)->Arg(100)->Arg(250)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

void plan_query(benchmark::State& state, Cost cost) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Matrix m = make_matrix(n, 0.1, 42);
  const ConsistentGraph g = consistent_graph(m.names, m.pairs);
  const Planner planner(g, m.refs);
  std::mt19937_64 rng(7);
  std::size_t found = 0, total = 0;
  for (auto _ : state) {
    const auto a = static_cast<std::uint32_t>(rng() % n), b = static_cast<std::uint32_t>(rng() % n);
    PlanResult r = planner.plan({a, b, std::nullopt, std::nullopt, cost});
    found += r.status == PlanStatus::Found;
    ++total;
    benchmark::DoNotOptimize(r);
  }
  state.counters["found_fraction"] = static_cast<double>(found) / static_cast<double>(std::max<std::size_t>(total, 1));
}
void graph_plan_query(benchmark::State& state) { plan_query(state, Cost::Switches); }
void graph_plan_query_time(benchmark::State& state) { plan_query(state, Cost::Time); }
BENCHMARK(graph_plan_query)->Arg(100)->Arg(250)->Arg(500)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(graph_plan_query_time)->Arg(100)->Arg(250)->Arg(500)->Arg(1000)->Unit(benchmark::kMicrosecond);

void graph_build_synthetic(benchmark::State& state) {
  const ModeLibrary lib = synthetic_library(static_cast<std::size_t>(state.range(0)), 1);
  double density = 0;
  for (auto _ : state) {
    BuiltGraph b = build_graph(lib);
    density = b.graph.edge_density();
    state.counters["tubes_s"] = b.timings.tubes;
    state.counters["pairs_s"] = b.timings.pairs;
    state.counters["graph_s"] = b.timings.graph;
  }
  state.counters["edge_density"] = density;
}
BENCHMARK(graph_build_synthetic)->Arg(6)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

// The store's and MPI's per-pair codec (docs/graph.md, "The incremental store" and "over MPI"):
// encode and decode every pair analysis of `switchyard synth --modes 40 --seed 2`; the
// counters are per pair.
namespace {
std::vector<reach::PairAnalysis> synthetic_pairs() {
  static const std::vector<reach::PairAnalysis> pairs = build_graph(synthetic_library(40, 2)).pairs;
  return pairs;
}
const TextMap kSame = [](std::string_view s) { return std::string(s); };
}  // namespace

void graph_encode_pair_analysis(benchmark::State& state) {
  const std::vector<reach::PairAnalysis> pairs = synthetic_pairs();
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const auto& p : pairs) bytes += encode_pair_analysis(p, kSame).size();
    benchmark::DoNotOptimize(bytes);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pairs.size()));
  state.counters["bytes_per_pair"] = static_cast<double>(bytes) / static_cast<double>(pairs.size());
}
BENCHMARK(graph_encode_pair_analysis)->Unit(benchmark::kMillisecond);

void graph_decode_pair_analysis(benchmark::State& state) {
  std::vector<std::string> enc;
  for (const auto& p : synthetic_pairs()) enc.push_back(encode_pair_analysis(p, kSame));
  for (auto _ : state) {
    for (const auto& e : enc) benchmark::DoNotOptimize(decode_pair_analysis(e, kSame));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * enc.size()));
}
BENCHMARK(graph_decode_pair_analysis)->Unit(benchmark::kMillisecond);
