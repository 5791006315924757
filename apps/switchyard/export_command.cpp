#include "cli.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <switchyard/graph.hpp>
#include <switchyard/graph/guard_export.hpp>
#include <switchyard/graph/guard_export_c.hpp>
#include <switchyard/supervisor/guard_file.hpp>
#include <switchyard/supervisor/supervisor.hpp>

namespace switchyard::cli {
namespace {

namespace sg = switchyard::graph;
using json = nlohmann::json;

/// A malformed plan file (exit 2).
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct Options {
  std::string library, plan_path, lang = "c", out_dir, name = "sy_guards";
  bool graph = false;
  bool dynamics = false;
  std::size_t vectors = 100000;
  std::uint64_t seed = 1;
};

double bound_of(const json& v, double missing) { return v.is_null() ? missing : v.get<double>(); }

/// A plan written by `switchyard plan --json`: sequence, references (r, allowed), switches
/// (entry_time). Throws UsageError naming the field.
sg::Plan read_plan_json(const std::string& path, const sg::ModeLibrary& lib) {
  std::ifstream in(path);
  if (!in) throw UsageError(fmt::format("{}: expected a readable plan file (switchyard plan --json)", path));
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw UsageError(fmt::format("{}: not JSON: {}", path, e.what()));
  }
  try {
    if (!j.value("found", false)) throw UsageError(fmt::format("{}: found: expected a plan that was found", path));
    sg::Plan p;
    for (const json& r : j.at("references")) {
      const auto mode = static_cast<std::uint32_t>(lib.index_of(r.at("mode").get<std::string>()));
      const json& rv = r.at("r");
      Eigen::VectorXd ref(static_cast<Eigen::Index>(rv.size()));
      for (std::size_t k = 0; k < rv.size(); ++k) ref(static_cast<Eigen::Index>(k)) = rv.at(k).get<double>();
      if (ref.size() != lib.modes[mode].reference_dim())
        throw UsageError(fmt::format("{}: references: mode {} expects {} components", path, lib.modes[mode].name,
                                     lib.modes[mode].reference_dim()));
      const json& a = r.at("allowed");
      Eigen::VectorXd lo(ref.size()), hi(ref.size());
      for (Eigen::Index k = 0; k < lo.size(); ++k) {
        lo(k) = bound_of(a.at("lower").at(static_cast<std::size_t>(k)), -std::numeric_limits<double>::infinity());
        hi(k) = bound_of(a.at("upper").at(static_cast<std::size_t>(k)), std::numeric_limits<double>::infinity());
      }
      sg::PlanStep s{mode, ref, Box(lo, hi, a.at("boundary").get<std::string>() == "open" ? Boundary::Open : Boundary::Closed)};
      p.steps.push_back(std::move(s));
    }
    for (const json& w : j.at("switches")) {
      sg::PlanSwitch s;
      s.from = static_cast<std::uint32_t>(lib.index_of(w.at("from").get<std::string>()));
      s.to = static_cast<std::uint32_t>(lib.index_of(w.at("to").get<std::string>()));
      s.entry_lower = w.at("entry_time").at(0).get<double>();
      s.entry_upper = w.at("entry_time").at(1).get<double>();
      s.condition = w.value("condition", "");
      p.switches.push_back(std::move(s));
    }
    if (p.steps.empty() || p.switches.size() + 1 != p.steps.size())
      throw UsageError(fmt::format("{}: expected one switch fewer than references", path));
    for (std::size_t k = 0; k < p.switches.size(); ++k)
      if (p.switches[k].from != p.steps[k].mode || p.switches[k].to != p.steps[k + 1].mode)
        throw UsageError(fmt::format("{}: switches[{}]: expected {} -> {}", path, k, lib.modes[p.steps[k].mode].name,
                                     lib.modes[p.steps[k + 1].mode].name));
    return p;
  } catch (const json::exception& e) {
    throw UsageError(fmt::format("{}: expected a plan as written by switchyard plan --json: {}", path, e.what()));
  }
}

/// A box inside both: the coordinatewise tighter bounds, open when either box is open (so it
/// lies inside the intersection whatever the boundaries).
Box inner_intersection(const Box& a, const Box& b) {
  const bool open = a.boundary() == Boundary::Open || b.boundary() == Boundary::Open;
  return Box(a.lower().cwiseMax(b.lower()), a.upper().cwiseMin(b.upper()), open ? Boundary::Open : Boundary::Closed);
}

/// A plan read from a file is trusted only as far as the library's own graph proves it: each
/// switch must be a transition of `graph` whose R_i^ij and R_j^ij hold the plan's references;
/// the entry times and the allowed reference boxes are then taken from the graph, not the file.
void verify_plan(const sg::ConsistentGraph& graph, const sg::ModeLibrary& lib, sg::Plan& plan) {
  for (std::size_t k = 0; k < plan.switches.size(); ++k) {
    sg::PlanSwitch& w = plan.switches[k];
    const Eigen::VectorXd& ri = plan.steps[k].reference;
    const Eigen::VectorXd& rj = plan.steps[k + 1].reference;
    std::optional<std::size_t> found;
    for (std::size_t t = 0; t < graph.transitions.size() && !found; ++t) {
      const sg::Transition& x = graph.transitions[t];
      if (x.from == w.from && x.to == w.to && contains(x.from_refs, ri).holds() && contains(x.to_refs, rj).holds()) found = t;
    }
    if (!found) {
      throw ExitWith{kUsage, fmt::format("--plan: switch {} ({} -> {} at r = {}, {}) is not a proven transition of the library's graph",
                                         k, lib.modes[w.from].name, lib.modes[w.to].name, g6(ri), g6(rj))};
    }
    const sg::Transition& x = graph.transitions[*found];
    w.transition = static_cast<std::uint32_t>(*found);
    w.entry_lower = x.entry_lower;
    w.entry_upper = x.entry_upper;
    plan.steps[k].allowed = k == 0 ? x.from_refs : inner_intersection(plan.steps[k].allowed, x.from_refs);
    plan.steps[k + 1].allowed = x.to_refs;
  }
}

int run_export(const Options& o) {
  if (o.graph == !o.plan_path.empty()) throw ExitWith{kUsage, "export: give exactly one of --plan PLAN.json and --graph"};
  if (!graph::valid_library_name(o.name)) {
    throw ExitWith{kUsage, fmt::format("--name: expected 1 to {} characters [A-Za-z0-9_], found \"{}\"", graph::kMaxNameLength,
                                       o.name.substr(0, 200))};
  }
  const std::filesystem::path dir(o.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ExitWith{kUsage, fmt::format("-o: cannot create the folder {}: {}", dir.string(), ec.message())};
  std::vector<std::filesystem::path> inputs{o.library};
  if (!o.plan_path.empty()) inputs.emplace_back(o.plan_path);
  Outputs outputs(inputs);
  auto add = [&](const std::string& suffix) { return outputs.add("-o", (dir / (o.name + suffix)).string()); };
  sg::OutputFile* guards = add(".guards");
  sg::OutputFile *header = nullptr, *source = nullptr, *vectors = nullptr, *dyn_header = nullptr, *dyn_source = nullptr;
  if (o.lang == "c") {
    header = add(".h");
    source = add(".c");
    vectors = add(".vectors");
    if (o.dynamics) {
      dyn_header = add("_dynamics.h");
      dyn_source = add("_dynamics.c");
    }
  }
  const sg::ModeLibrary lib = load(o.library);
  supervisor::GuardTable table;
  try {
    const sg::BuiltGraph b = build(lib, sg::BuildOptions::from(lib.analysis));
    if (o.graph) {
      table = sg::guard_table(lib.modes, b.graph);
    } else {
      sg::Plan plan = read_plan_json(o.plan_path, lib);
      verify_plan(b.graph, lib, plan);
      table = sg::guard_table(lib.modes, plan);
    }
  } catch (const std::invalid_argument& e) {
    throw ExitWith{kUsage, e.what()};
  }
  const supervisor::Supervisor sup(table);
  if (o.lang == "c") {
    const sg::CGuardCode code = sg::guard_c_code(sup.table(), o.name);
    Outputs::write(header, code.header);
    Outputs::write(source, code.source);
    Outputs::write(vectors, sg::guard_test_vectors(lib.modes, sup, o.vectors, o.seed));
    if (o.dynamics) {
      const sg::CGuardCode dyn = sg::dynamics_c_code(lib.modes, o.name);
      Outputs::write(dyn_header, dyn.header);
      Outputs::write(dyn_source, dyn.source);
    }
  }
  Outputs::write(guards, supervisor::format_guard_file(sup.table()));
  outputs.commit();
  std::printf("guards: %zu modes, %zu transitions, %zu plan steps, %zu rows -> %s\n", sup.mode_count(), sup.transition_count(),
              sup.plan_length(), sup.table().rows.size(), dir.string().c_str());
  return kOk;
}

}  // namespace

Command add_export_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("export", "write the guards of a plan or graph for the on-line supervisor (docs/supervisor.md)");
  cmd->add_option("library", o->library, "mode library file (TOML)")->required();
  cmd->add_option("--plan", o->plan_path, "a plan written by `switchyard plan --json`");
  cmd->add_flag("--graph", o->graph, "every transition of the library's consistent graph (built here)");
  cmd->add_option("--lang", o->lang, "c: NAME.h, NAME.c, NAME.vectors and NAME.guards; guards (or bin): NAME.guards only")
      ->check(CLI::IsMember({"c", "guards", "bin"}));
  cmd->add_option("-o,--out", o->out_dir, "output folder (created if missing)")->required();
  cmd->add_option("--name", o->name, "file stem");
  cmd->add_option("--vectors", o->vectors, "number of test vectors for --lang c")->check(CLI::Range(std::size_t{0}, std::size_t{10000000}));
  cmd->add_option("--seed", o->seed, "seed of the test vectors");
  cmd->add_flag("--dynamics", o->dynamics, "--lang c: also NAME_dynamics.h/.c, the modes' linear error dynamics (for examples)");
  return {cmd, [o] { return run_export(*o); }};
}

}  // namespace switchyard::cli
