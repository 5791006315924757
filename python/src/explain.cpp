// explain for Python: one pair's verdict and the inequality that decided it, the dict of
// `switchyard explain --json` (graph::explained_pair_json parsed by Python's json module, so
// the fields are the command line's by construction), or its words; and assumption1, each
// mode's proof that its trajectories stay in X_i (graph::mode_assumption1, as check and graph).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cmath>
#include <vector>
#include <optional>
#include <string>

#include <switchyard/graph/assumption1.hpp>
#include <switchyard/graph/explain_pair.hpp>
#include <switchyard/reach/cancelled.hpp>
#include <switchyard/reach/tube_limits.hpp>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "settings_overrides.hpp"

namespace py = pybind11;

namespace switchyard::python {

namespace {

py::object explain(const graph::ModeLibrary& lib, const std::string& from_mode, const std::string& to_mode,
                   std::optional<Eigen::VectorXd> from_ref, std::optional<Eigen::VectorXd> to_ref, bool text, std::optional<double> step,
                   std::optional<double> horizon, std::optional<double> pair_horizon, std::optional<int> max_order) {
  const graph::AnalysisSettings s = Overrides{step, horizon, pair_horizon, max_order, std::nullopt}.settings(lib);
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

py::object bound(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); }

/// The "assumption1" object of the graph JSON's modes entries, as a dict.
py::dict assumption1_dict(const reach::InvarianceResult& a) {
  py::dict d;
  d["verdict"] = reach::to_string(a.verdict);
  if (a.references) {
    py::list lo, hi;
    for (Eigen::Index l = 0; l < a.references->dim(); ++l) {
      lo.append(bound(a.references->lower()(l)));
      hi.append(bound(a.references->upper()(l)));
    }
    py::dict r;
    r["lower"] = lo;
    r["upper"] = hi;
    r["boundary"] = a.references->boundary() == Boundary::Open ? "open" : "closed";
    d["references"] = r;
  } else {
    d["references"] = py::none();
  }
  d["reason"] = a.reason;
  return d;
}

py::dict assumption1(const graph::ModeLibrary& lib, const std::optional<std::string>& mode, std::optional<double> step,
                     std::optional<double> horizon, std::optional<int> max_order) {
  const reach::TubeOptions o = Overrides{step, horizon, std::nullopt, max_order, std::nullopt}.settings(lib).tube;
  std::vector<std::size_t> which;
  if (mode) which.push_back(lib.index_of(*mode));
  else for (std::size_t i = 0; i < lib.modes.size(); ++i) which.push_back(i);
  for (std::size_t i : which) reach::check_tube_limits(lib.modes[i], o);
  const auto results = run_interruptible<std::vector<reach::InvarianceResult>>([&](const std::atomic<bool>* cancel) {
    std::vector<reach::InvarianceResult> out;
    for (std::size_t i : which) {
      if (reach::cancel_requested(cancel)) throw reach::Cancelled("assumption1: cancelled");
      out.push_back(graph::mode_assumption1(lib.modes[i], o, nullptr));
    }
    return out;
  });
  py::dict d;
  for (std::size_t k = 0; k < which.size(); ++k) d[py::str(lib.modes[which[k]].name)] = assumption1_dict(results[k]);
  return d;
}

}  // namespace

void bind_explain(py::module_& m) {
  m.def("assumption1", &assumption1, py::arg("lib"), py::arg("mode") = py::none(), py::kw_only(), py::arg("step") = py::none(),
        py::arg("horizon") = py::none(), py::arg("max_order") = py::none(),
        "Assumption 1 per mode, as `switchyard check` prints it and the graph JSON's modes entries carry it: for which\n"
        "references every trajectory from S_i(r) stays in X_i for all t >= 0. Returns {mode name: {\"verdict\" (\"proven\",\n"
        "\"proven-on-part\", \"unknown\"), \"references\" ({lower, upper, boundary}, None where proven nowhere), \"reason\"}},\n"
        "for every mode or the one named. build_graph uses only the proven part. Ctrl-C stops it between modes.");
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
