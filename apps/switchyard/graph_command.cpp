// switchyard graph: the consistent control mode graph of a library (Algorithm 1).

#include "cli.hpp"

#include <algorithm>
#include <numeric>
#include <thread>

#include <tbb/global_control.h>

#ifdef SWITCHYARD_HAVE_MIMALLOC
#include <mimalloc.h>
#endif

#ifdef SWITCHYARD_HAVE_MPI
#include "mpi/graph_mpi.hpp"
#endif

namespace switchyard::cli {

namespace sg = switchyard::graph;
namespace sr = switchyard::reach;

namespace {

void print_summary(const Out& out, const sg::ModeLibrary& lib, const sg::BuiltGraph& b, bool verbose) {
  const sg::ConsistentGraph& g = b.graph;
  std::size_t nc = 0, np = 0, nu = 0, cover = 0;
  for (const auto& r : g.rejected) {
    nc += r.kind == sg::RejectionKind::NotConsistent;
    np += r.kind == sg::RejectionKind::NotProduct;
    nu += r.kind == sg::RejectionKind::Unknown;
  }
  for (const auto& t : g.transitions) cover += t.origin == sg::Origin::ProductCover;
  out("library {}: {} modes over [{}]\n", lib.name.empty() ? "(unnamed)" : lib.name, g.modes.size(), fmt::join(lib.states, ", "));
  out("transitions: {} of {} ordered pairs (edge density {:.4f}){}\n", g.transitions.size(), g.modes.size() * g.modes.size(),
      g.edge_density(), cover ? fmt::format(", {} of them product-cover pieces (beyond the paper)", cover) : std::string());
  out("rejected: {} {}, {} {}, {} {}\n", nc, sg::to_string(sg::RejectionKind::NotConsistent), np,
      sg::to_string(sg::RejectionKind::NotProduct), nu, sg::to_string(sg::RejectionKind::Unknown));
  out("submodes: {}, submode links: {}\n", g.submode_count(), g.link_count());
  out("time: tubes {:.3f} s, pairs {:.3f} s, Algorithm 1 graph {:.3f} s\n", b.timings.tubes, b.timings.pairs, b.timings.graph);
  if (!verbose) return;
  for (const auto& x : g.transitions) {
    out("  {0} -> {1}: R_{0}^({0},{1}) = {2}, R_{1}^({0},{1}) = {3}, entry in [{4:.6g}, {5:.6g}] s{6}\n", g.modes[x.from], g.modes[x.to],
        g6(x.from_refs), g6(x.to_refs), x.entry_lower, x.entry_upper,
        x.origin == sg::Origin::ProductCover ? " [product cover]" : "");
  }
  for (const auto& r : g.rejected) {
    out("  {} -/-> {} ({}): {}\n", g.modes[r.from], g.modes[r.to], sg::to_string(r.kind), r.reason);
    if (r.explanation.set != sr::DecidingSet::None) out("      explanation: {}\n", sr::describe(r.explanation));
  }
}

struct GraphArgs {
  std::string library;
  std::optional<std::string> json, dot;
  bool verbose = false;
  AnalysisFlags analysis;
  std::optional<std::string> store;
  bool rebuild_store = false;
};

#ifdef SWITCHYARD_HAVE_MPI
// Under mpirun: rank 0 runs the command (outputs, summary) and hands out rows; the other ranks
// load the same library and compute rows. Any error ends the whole job (MPI_Abort), so that no
// rank waits forever and rank 0 commits no output.
int run_graph_mpi(const GraphArgs& a, const MpiSession& mpi) {
  // The ranks of one node share its cores: each one's threads get its share.
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const int per_node = std::max(1, local ? std::atoi(local) : 1);
  const int threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / per_node);
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  try {
    if (a.store) throw ExitWith{kUsage, "--store is not supported under MPI yet (run the store build in one process)"};
    if (mpi.rank() != 0) {
      const sg::ModeLibrary lib = load(a.library);
      serve_graph_mpi_rows(mpi, lib, a.analysis.options(lib));
      return kOk;
    }
    Outputs outputs({a.library});
    sg::OutputFile* json = outputs.add("--json", a.json);
    sg::OutputFile* dot = outputs.add("--dot", a.dot);
    const Out out{outputs.any_stdout()};
    const sg::ModeLibrary lib = load(a.library);
    sg::BuildOptions options = a.analysis.options(lib);
    Progress progress(fmt::format("analysing {} pairs on {} ranks", lib.modes.size() * lib.modes.size(), mpi.size()));
    options.progress = [&progress](std::size_t d, std::size_t t) { progress(d, t); };
    MpiBuildStats stats;
    const sg::BuiltGraph b = build_graph_mpi_root(mpi, lib, options, stats);
    progress.finish();
    print_summary(out, lib, b, a.verbose || lib.modes.size() <= 20);
    out("mpi: {} ranks ({} threads each), rows computed per rank: {}; received {} bytes for {} pairs ({:.0f} bytes per pair)\n",
        mpi.size(), threads, fmt::join(stats.rows_per_rank, " "), stats.bytes_received, stats.pairs_received,
        stats.pairs_received ? static_cast<double>(stats.bytes_received) / static_cast<double>(stats.pairs_received) : 0.0);
    std::vector<double> rs = stats.row_seconds;
    std::sort(rs.begin(), rs.end());
    const auto at = [&rs](double q) { return rs[static_cast<std::size_t>(q * static_cast<double>(rs.size() - 1))]; };
    out("mpi: seconds per row (a tube and {} pairs): min {:.4f}, median {:.4f}, p90 {:.4f}, p99 {:.4f}, max {:.4f}, sum {:.3f}\n",
        lib.modes.size(), at(0), at(0.5), at(0.9), at(0.99), at(1), std::accumulate(rs.begin(), rs.end(), 0.0));
    if (json != nullptr) sg::write_graph_json(b.graph, json->stream());
    Outputs::write(dot, dot != nullptr ? sg::graph_dot(b.graph) : std::string());
    outputs.commit();
    return kOk;
  } catch (const ExitWith& e) {
    mpi.abort(e.code, e.message);
  } catch (const std::exception& e) {
    mpi.abort(kInternal, fmt::format("internal error: {}", e.what()));
  }
}
#endif

// A graph build at N = 500 touches about 0.8 GB of fresh memory (the pair results, the graph, the
// JSON text), and each pair's table is allocated and freed again. With 4 KB pages, and with
// mimalloc handing freed segments back to the OS (decommit) only to fault them in again for
// the next pair, the page faults cost more CPU on this VM than the stored results' reading.
// A batch run keeps what it has committed (its peak is the same either way) and takes 2 MB
// pages (transparent huge pages through madvise): docs/graph.md, "The incremental store".
void tune_allocator_for_batch() {
#ifdef SWITCHYARD_HAVE_MIMALLOC
  mi_option_enable(mi_option_large_os_pages);
  mi_option_disable(mi_option_allow_decommit);
#endif
}

int run_graph(const GraphArgs& a) {
  tune_allocator_for_batch();
#ifdef SWITCHYARD_HAVE_MPI
  const MpiSession mpi;
  if (mpi.active()) return run_graph_mpi(a, mpi);
#endif
  Outputs outputs({a.library});
  sg::OutputFile* json = outputs.add("--json", a.json);
  sg::OutputFile* dot = outputs.add("--dot", a.dot);
  const Out out{outputs.any_stdout()};
  const sg::ModeLibrary lib = load(a.library);
  const sg::BuildOptions options = a.analysis.options(lib);
  sg::BuiltGraph b;
  if (a.store) {
    sg::ResultStore store = open_store(*a.store, {a.library}, outputs, a.rebuild_store);
    sg::StoredBuild sb = build_with_store(lib, options, store, a.library);
    b = std::move(sb.built);
    print_summary(out, lib, b, a.verbose || lib.modes.size() <= 20);
    out("store {}: computed {} tubes and {} pairs, read {} tubes and {} pairs\n", *a.store, sb.stats.tubes_computed,
        sb.stats.pairs_computed, sb.stats.tubes_read, sb.stats.pairs_read);
  } else {
    b = build(lib, options);
    print_summary(out, lib, b, a.verbose || lib.modes.size() <= 20);
  }
  // Streamed: the JSON of a large graph is gigabytes.
  if (json != nullptr) sg::write_graph_json(b.graph, json->stream());
  Outputs::write(dot, dot != nullptr ? sg::graph_dot(b.graph) : std::string());
  outputs.commit();
  return kOk;
}

}  // namespace

Command add_graph_command(CLI::App& app) {
  auto a = std::make_shared<GraphArgs>();
  CLI::App* cmd = app.add_subcommand("graph", "build the consistent control mode graph (Algorithm 1) of a mode library");
  cmd->add_option("library", a->library, "mode library file (TOML)")->required();
  cmd->add_option("--json", a->json, "write the graph as JSON to FILE ('-': stdout)");
  cmd->add_option("--dot", a->dot, "write the graph as Graphviz DOT to FILE ('-': stdout)");
  cmd->add_flag("-v,--verbose", a->verbose, "list every transition and every rejected pair with its reason (default when N <= 20)");
  a->analysis.add(cmd);
  cmd->add_option("--store", a->store,
                  "keep every tube and pair analysis in this SQLite file and compute only what it lacks (docs/graph.md)");
  cmd->add_flag("--rebuild-store", a->rebuild_store, "start --store FILE afresh (deleting what it holds, e.g. a corrupt file)")
      ->needs("--store");
  return {cmd, [a] { return run_graph(*a); }};
}

}  // namespace switchyard::cli
