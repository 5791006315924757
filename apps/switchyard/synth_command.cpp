// switchyard synth: a synthetic flight-guidance-like mode library (scale tests).

#include "cli.hpp"

namespace switchyard::cli {

namespace sg = switchyard::graph;

namespace {

struct SynthArgs {
  std::size_t modes = 100;
  std::uint64_t seed = 1;
  std::optional<std::string> out = "-";
  bool no_density = false;
  sg::SynthOptions family;
  std::string hold_set = "disc";
};

int run_synth(const SynthArgs& a) {
  Outputs outputs({});
  sg::OutputFile* file = outputs.add("-o", a.out);
  const Out out{outputs.any_stdout()};
  sg::SynthOptions family = a.family;
  family.hold_ball = a.hold_set == "disc";
  const sg::ModeLibrary lib = sg::synthetic_library(a.modes, a.seed, family);
  const std::string text = sg::library_to_toml(lib);
  if (!a.no_density) {
    const sg::BuiltGraph b = build(lib, sg::BuildOptions::from(lib.analysis));
    out("synthetic library: {} modes, seed {}: {} transitions, edge density {:.4f}, {} submodes, {} links\n", a.modes, a.seed,
        b.graph.transitions.size(), b.graph.edge_density(), b.graph.submode_count(), b.graph.link_count());
    out("time: tubes {:.3f} s, pairs {:.3f} s, graph {:.3f} s\n", b.timings.tubes, b.timings.pairs, b.timings.graph);
  } else {
    out("synthetic library: {} modes, seed {}\n", a.modes, a.seed);
  }
  Outputs::write(file, text);
  outputs.commit();
  return kOk;
}

}  // namespace

Command add_synth_command(CLI::App& app) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand("synth", "write a synthetic flight-guidance-like mode library (scale tests)");
  cmd->add_option("--modes", a->modes, "number of modes")->required()->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  cmd->add_option("--seed", a->seed, "random seed");
  cmd->add_option("-o,--out", a->out, "library file to write ('-': stdout)");
  cmd->add_flag("--no-density", a->no_density, "do not build the graph to print the edge density");
  cmd->add_option("--channels", a->family.channels, "guidance channels besides speed: 2 is lateral + vertical (state dimension 2 C + 1)")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  cmd->add_option("--hold-set", a->hold_set, "initial set of a hold: disc (radius 1) or square (half-width 0.85)")
      ->check(CLI::IsMember({"disc", "square"}))
      ->capture_default_str();
  cmd->add_option("--disturbance", a->family.disturbance, "half-width of the disturbance box on each tracked coordinate")
      ->check(kFinite & CLI::Range(0.0, 1.0e6))
      ->capture_default_str();
  return {cmd, [a] { return run_synth(*a); }};
}

}  // namespace switchyard::cli
