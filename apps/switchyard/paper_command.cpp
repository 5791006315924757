// switchyard paper: the paper's helicopter example, its results and figures.

#include "cli.hpp"

#if defined(SWITCHYARD_HAVE_HELICOPTER) && __has_include(<switchyard/helicopter/paper.hpp>)
#include <switchyard/helicopter/paper.hpp>
#define SWITCHYARD_PAPER 1
#endif
#if defined(SWITCHYARD_HAVE_FIGURES) && __has_include(<switchyard/figures/paper_figures.hpp>)
#include <switchyard/figures/paper_figures.hpp>
#define SWITCHYARD_PAPER_FIGURES 1
#endif

namespace switchyard::cli {

namespace {

int run_paper(const std::string& out_dir) {
#ifdef SWITCHYARD_PAPER
  const int rc = switchyard::helicopter::run_paper(out_dir);
#ifdef SWITCHYARD_PAPER_FIGURES
  // The figures are drawn from the computed data whatever the table says; the exit code
  // still reports rows that do not match the paper (run_paper's non-zero status).
  const int figures_rc = switchyard::figures::write_paper_figures(out_dir);
  return rc != 0 ? rc : figures_rc;
#endif
  return rc;
#else
  (void)out_dir;
  throw ExitWith{kInternal, "this switchyard was built without the helicopter example (apps/helicopter)"};
#endif
}

}  // namespace

Command add_paper_command(CLI::App& app) {
  auto out_dir = std::make_shared<std::string>("figures");
  CLI::App* cmd = app.add_subcommand("paper", "reproduce the paper's helicopter example (figures and results)");
  cmd->add_option("--out", *out_dir, "output folder");
  return {cmd, [out_dir] { return run_paper(*out_dir); }};
}

}  // namespace switchyard::cli
