// switchyard_figures_tool OUT_DIR: writes the paper's figures (PNG, SVG, PDF) into OUT_DIR.
#include <cstdio>
#include <filesystem>

#include <switchyard/figures/paper_figures.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n  writes the figures of the paper (Figs. 1-7) as PNG, SVG and PDF\n",
                 argc > 0 ? argv[0] : "switchyard_figures_tool");
    return 2;
  }
  return switchyard::figures::write_paper_figures(std::filesystem::path(argv[1]));
}
