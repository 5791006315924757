// The paper from Python (`switchyard paper`): the helicopter example of Section 5 computed, its
// side-by-side report and JSON, and optionally the figures. Built only when the helicopter (and,
// for the figures, the figure) application libraries are (SWITCHYARD_HAVE_HELICOPTER /
// SWITCHYARD_HAVE_FIGURES); otherwise paper() says so.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "bindings.hpp"

#if defined(SWITCHYARD_HAVE_HELICOPTER)
#include <switchyard/graph/output_file.hpp>
#include <switchyard/helicopter/paper.hpp>
#endif
#if defined(SWITCHYARD_HAVE_FIGURES)
#include <switchyard/figures/paper_figures.hpp>
#endif

namespace py = pybind11;

namespace switchyard::python {

namespace {

py::dict paper(const std::optional<std::filesystem::path>& out_dir, bool figures, std::size_t monte_carlo_runs, std::uint64_t seed) {
#if defined(SWITCHYARD_HAVE_HELICOPTER)
  helicopter::PaperOptions o;
  o.monte_carlo_runs = monte_carlo_runs;
  o.seed = seed;
  o.progress = false;
  std::string report, json;
  bool matches = false;
  int figures_status = -1;
  {
    const py::gil_scoped_release release;
    const helicopter::PaperResults r = helicopter::compute_paper_results(o);
    report = helicopter::paper_report(r);
    json = helicopter::paper_json(r);
    matches = helicopter::matches_paper(r);
    if (out_dir) {
      std::filesystem::create_directories(*out_dir);
      graph::write_file_atomically(*out_dir / "paper-results.json", json);
    }
#if defined(SWITCHYARD_HAVE_FIGURES)
    if (out_dir && figures) figures_status = figures::write_paper_figures(*out_dir);
#endif
  }
  if (out_dir && figures && figures_status < 0) throw std::runtime_error("paper: this switchyard was built without the figures (apps/figures)");
  py::dict d;
  d["matches_paper"] = matches;
  d["report"] = report;
  d["results"] = py::module_::import("json").attr("loads")(json);
  d["figures_written"] = figures_status == 0;
  return d;
#else
  (void)out_dir, (void)figures, (void)monte_carlo_runs, (void)seed;
  throw std::runtime_error("paper: this switchyard was built without the helicopter example (apps/helicopter)");
#endif
}

}  // namespace

void bind_paper(py::module_& m) {
  m.def("paper", &paper, py::arg("out_dir") = py::none(), py::kw_only(), py::arg("figures") = true, py::arg("monte_carlo_runs") = 10000,
        py::arg("seed") = 2001,
        "The paper's helicopter example (Section 5), computed as `switchyard paper` computes it: the modes with sound\n"
        "remainder bounds, Algorithm 1, the takeoff plan, the nonlinear simulation and the Monte Carlo validation.\n"
        "Returns {\"matches_paper\", \"report\" (the side-by-side text), \"results\" (paper-results.json), \"figures_written\"}.\n"
        "With out_dir: writes paper-results.json there and, with figures=True, every figure (PNG, SVG, PDF), as\n"
        "`switchyard paper --out out_dir`. Minutes of work without the GIL; a Ctrl-C is acted on when it returns.");
}

}  // namespace switchyard::python
