// The reach tube of one mode for Python (reach::ModeTube): its sample times and, for a
// reference r, the sound enclosures of the tracked state at each sample and over each segment
// between samples, in state coordinates.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include <switchyard/graph/library.hpp>
#include <switchyard/reach/mode_tube.hpp>

#include "bindings.hpp"

namespace py = pybind11;

namespace switchyard::python {

namespace {

/// z ⊕ {M d} for the interval matrix M = mid ± rad and d = r − r0: the centre moves by mid d,
/// and the radius rad |d| becomes axis generators rounded up (the same enclosure as the paper
/// figures' tube_state_set, apps/figures/src/paper_data.cpp).
Zonotope add_map(const Zonotope& z, const reach::MatrixEnclosure& M, const Eigen::VectorXd& d) {
  const Eigen::VectorXd c = z.center() + M.mid * d;
  const Eigen::VectorXd rad = M.rad * d.cwiseAbs();
  std::vector<Eigen::Index> nz;
  for (Eigen::Index i = 0; i < rad.size(); ++i) {
    if (rad(i) > 0.0) nz.push_back(i);
  }
  Eigen::MatrixXd G(z.dim(), z.num_generators() + static_cast<Eigen::Index>(nz.size()));
  G.leftCols(z.num_generators()) = z.generators();
  Eigen::Index col = z.num_generators();
  for (Eigen::Index i : nz) {
    G.col(col).setZero();
    G(i, col) = std::nextafter(rad(i), std::numeric_limits<double>::infinity());
    ++col;
  }
  return Zonotope(c, G);
}

Eigen::VectorXd offset_of(const reach::ModeTube& t, const Eigen::VectorXd& r) {
  if (r.size() != t.m) throw std::invalid_argument(fmt::format("tube: expected a reference of {} components, found {}", t.m, r.size()));
  return r - t.reference_origin;
}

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
            const std::size_t s = checked_sample(t, k, t.size());
            return add_map(t.point_set(s), t.point_map(s), offset_of(t, r));
          },
          py::arg("k"), py::arg("r"))
      .def(
          "segment_set",
          [](const reach::ModeTube& t, long k, const Eigen::VectorXd& r) {
            const std::size_t s = checked_sample(t, k, t.size() - 1);
            return add_map(t.segment_set(s), t.segment_map(s), offset_of(t, r));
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
