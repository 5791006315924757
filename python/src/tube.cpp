// The reach tube of one mode for Python (reach::ModeTube): its sample times and, for a
// reference r, the sound enclosures of the tracked state at each sample and over each segment
// between samples, in state coordinates.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <vector>

#include <fmt/format.h>

#include <switchyard/graph/library.hpp>
#include <switchyard/reach/mode_tube.hpp>
#include <switchyard/reach/tube_at_reference.hpp>

#include "bindings.hpp"

namespace py = pybind11;

namespace switchyard::python {

namespace {

std::size_t checked_sample(const reach::ModeTube& t, long k, std::size_t size) {
  if (k < 0 || static_cast<std::size_t>(k) >= size) throw py::index_error(fmt::format("tube: index {} outside [0, {})", k, size));
  (void)t;
  return static_cast<std::size_t>(k);
}

}  // namespace

void bind_tube(py::module_& m) {
  py::class_<reach::ModeTube>(m, "ModeTube",
                              "The sound reach tube of one mode: for every reference r and every start in S_i(r), the\n"
                              "tracked state x[tracked] lies in state_set(k, r) at times[k] and in segment_set(k, r) over\n"
                              "[times[k], times[k+1]] (zonotopes over the tracked coordinates, in their order).")
      .def_readonly("times", &reach::ModeTube::times)
      .def_readonly("tracked", &reach::ModeTube::tracked)
      .def_readonly("converged", &reach::ModeTube::converged)
      .def_readonly("mode", &reach::ModeTube::mode_name)
      .def_readonly("initial_approximation", &reach::ModeTube::initial_approximation)
      .def("__len__", &reach::ModeTube::size)
      .def(
          "state_set",
          [](const reach::ModeTube& t, long k, const Eigen::VectorXd& r) {
            return reach::state_set_at(t, checked_sample(t, k, t.size()), r);
          },
          py::arg("k"), py::arg("r"))
      .def(
          "segment_set",
          [](const reach::ModeTube& t, long k, const Eigen::VectorXd& r) {
            return reach::segment_set_at(t, checked_sample(t, k, t.size() - 1), r);
          },
          py::arg("k"), py::arg("r"));
  m.def(
      "mode_tube",
      [](const graph::ModeLibrary& lib, const std::string& mode, std::optional<double> step, std::optional<double> horizon,
         std::optional<int> max_order) {
        reach::TubeOptions o = lib.analysis.tube;
        if (step) o.step = *step;
        if (horizon) o.horizon = *horizon;
        if (max_order) o.max_order = *max_order;
        const reach::SetpointMode& md = lib.modes[lib.index_of(mode)];
        const py::gil_scoped_release release;
        return reach::mode_tube(md, o);
      },
      py::arg("lib"), py::arg("mode"), py::kw_only(), py::arg("step") = py::none(), py::arg("horizon") = py::none(),
      py::arg("max_order") = py::none(), "The tube of a mode of the library, with the library's [analysis] settings (overridable).");
}

}  // namespace switchyard::python
