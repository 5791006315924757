// switchyard: the command line of the toolkit (docs/graph.md). One file per subcommand;
// cli.hpp holds what they share and the exit codes.

#include <cstdio>
#include <exception>
#include <vector>

#include <CLI/CLI.hpp>

#include <switchyard/graph/output_file.hpp>

#include "cli.hpp"

namespace sc = switchyard::cli;

namespace {

int run(int argc, char** argv) {
  CLI::App app{"switchyard: mode switching synthesis for reachability specifications (Koo, Pappas, Sastry, HSCC 2001)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("switchyard ") + SWITCHYARD_VERSION);
  app.option_defaults()->always_capture_default();
  app.footer(
      "Exit codes: 0 success, 1 internal or I/O error, 2 usage error, 3 invalid mode library, 4 no plan exists,\n"
      "5 a given reference was rejected, 6 a simulated run failed, 7 unusable result store. Output FILE '-' means standard output.");
  const std::vector<sc::Command> commands{sc::add_graph_command(app), sc::add_plan_command(app),  sc::add_sweep_command(app),
                                          sc::add_simulate_command(app), sc::add_synth_command(app), sc::add_check_command(app),
                                          sc::add_paper_command(app), sc::add_export_command(app), sc::add_plot_command(app),
                                          sc::add_store_command(app), sc::add_explain_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? sc::kOk : sc::kUsage;
  }
  for (const auto& c : commands) {
    if (c.app->parsed()) return c.run();
  }
  return sc::kUsage;
}

}  // namespace

int main(int argc, char** argv) {
  switchyard::graph::remove_pending_outputs_on_signals();
  try {
    return run(argc, argv);
  } catch (const sc::ExitWith& e) {
    std::fprintf(stderr, "switchyard: %s\n", e.message.c_str());
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "switchyard: internal error: %s\n", e.what());
    return sc::kInternal;
  }
}
