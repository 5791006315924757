// switchyard graph: the consistent control mode graph of a library (Algorithm 1).

#include "cli.hpp"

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
};

int run_graph(const GraphArgs& a) {
  Outputs outputs({a.library});
  sg::OutputFile* json = outputs.add("--json", a.json);
  sg::OutputFile* dot = outputs.add("--dot", a.dot);
  const Out out{outputs.any_stdout()};
  const sg::ModeLibrary lib = load(a.library);
  const sg::BuiltGraph b = build(lib, a.analysis.options(lib));
  print_summary(out, lib, b, a.verbose || lib.modes.size() <= 20);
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
  return {cmd, [a] { return run_graph(*a); }};
}

}  // namespace switchyard::cli
