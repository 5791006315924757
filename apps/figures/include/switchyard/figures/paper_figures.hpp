#pragma once
// The figures of Koo, Pappas and Sastry (HSCC 2001), Figs. 1-7, regenerated from computed data:
// the helicopter's four modes and their reach tubes (switchyard::helicopter, switchyard::reach),
// the consistent control mode graph (switchyard::graph) and the nonlinear simulation of the
// high-altitude takeoff, drawn with switchyard::render. Nothing is drawn by hand: every set is
// a projection of a computed set, every curve a computed trajectory. See figures/README.md.

#include <filesystem>
#include <string>
#include <vector>

namespace switchyard::figures {

/// One written figure: its paper number ("1", "4a", ...), the file stem and a caption.
struct FigureInfo {
  std::string paper_figure;
  std::string stem;
  std::string caption;
};

/// The figures write_paper_figures writes (each as STEM.png, STEM.svg and STEM.pdf).
std::vector<FigureInfo> paper_figure_list();

/// Builds the modes, the graph and the simulation, and writes every figure of the paper into
/// out_dir (created when missing) as PNG, SVG and PDF, printing one line per file written.
/// Returns 0 on success; on failure prints the reason to stderr and returns 1.
int write_paper_figures(const std::filesystem::path& out_dir);

}  // namespace switchyard::figures
