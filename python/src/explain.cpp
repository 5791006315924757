// explain for Python: one pair's verdict and the inequality that decided it, the dict of
// `switchyard explain --json` (graph::explained_pair_json parsed by Python's json module, so
// the fields are the command line's by construction), or its words.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <atomic>
#include <optional>
#include <string>

#include <switchyard/graph/explain_pair.hpp>
#include <switchyard/reach/tube_limits.hpp>

#include "bindings.hpp"
#include "interruptible.hpp"

namespace py = pybind11;

namespace switchyard::python {

namespace {

py::object explain(const graph::ModeLibrary& lib, const std::string& from_mode, const std::string& to_mode,
                   std::optional<Eigen::VectorXd> from_ref, std::optional<Eigen::VectorXd> to_ref, bool text, std::optional<double> step,
                   std::optional<double> horizon, std::optional<double> pair_horizon, std::optional<int> max_order) {
  graph::AnalysisSettings s = lib.analysis;
  if (step) s.tube.step = *step;
  if (horizon) s.tube.horizon = *horizon;
  if (pair_horizon) s.pair_horizon = *pair_horizon;
  if (max_order) s.tube.max_order = *max_order;
  graph::validate_analysis(s);
  const auto i = static_cast<std::uint32_t>(lib.index_of(from_mode));
  const auto j = static_cast<std::uint32_t>(lib.index_of(to_mode));
  reach::check_tube_limits(lib.modes[i], s.tube);
  const graph::BuildOptions o = graph::BuildOptions::from(s);
  const graph::ExplainedPair e = run_interruptible<graph::ExplainedPair>([&](const std::atomic<bool>*) {
    const reach::ModeTube tube = reach::mode_tube(lib.modes[i], o.tube);
    return graph::explain_pair(lib, i, j, from_ref, to_ref, tube, o);
  });
  if (text) return py::str(graph::explained_pair_text(lib, e));
  return py::module_::import("json").attr("loads")(graph::explained_pair_json(lib, e));
}

}  // namespace

void bind_explain(py::module_& m) {
  m.def("explain", &explain, py::arg("lib"), py::arg("from_mode"), py::arg("to_mode"), py::arg("from_ref") = py::none(),
        py::arg("to_ref") = py::none(), py::kw_only(), py::arg("text") = false, py::arg("step") = py::none(), py::arg("horizon") = py::none(),
        py::arg("pair_horizon") = py::none(), py::arg("max_order") = py::none(),
        "One pair's verdict and the inequality that decided it, as `switchyard explain`: at one reference pair\n"
        "(from_ref and to_ref both given) or over R_i x R_j (neither). Returns the dict of `switchyard explain --json`\n"
        "(verdict, reason, entry_time, witness, explanation: set, inequality, coordinate, margin, hint, ...), or with\n"
        "text=True the command's words. The keywords override the library's [analysis] settings. Runs without the\n"
        "GIL; a Ctrl-C is acted on when the pair's analysis returns (one tube and one pair: seconds at most).");
}

}  // namespace switchyard::python
