// From a plant to modes, for Python: lqr and place_poles (gains), regulator_mode (a linear
// plant under state feedback in one call, model::regulator_mode). Nonlinear plants stay C++
// (model::nonlinear_regulator_mode differentiates f and k templated on the scalar type, which a
// Python callable cannot be).
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include <switchyard/model/linear_plant.hpp>
#include <switchyard/model/lqr.hpp>
#include <switchyard/model/pole_placement.hpp>

#include "bindings.hpp"
#include "mode_sets.hpp"

namespace py = pybind11;

namespace switchyard::python {

namespace {

const char* status_name(reach::HurwitzStatus s) {
  switch (s) {
    case reach::HurwitzStatus::Proven: return "proven";
    case reach::HurwitzStatus::Refuted: return "refuted";
    case reach::HurwitzStatus::NotProven: break;
  }
  return "not-proven";
}

py::dict hurwitz_dict(const reach::HurwitzProof& p) {
  py::dict d;
  d["status"] = status_name(p.status);
  d["reason"] = p.reason;
  d["abscissa_estimate"] = p.abscissa_estimate;
  return d;
}

/// feedforward: None, or (offset, map) with offset m_u numbers and map m_u x m.
std::optional<model::FeedForward> feedforward_of(const py::object& given) {
  if (given.is_none()) return std::nullopt;
  const auto t = given.cast<py::tuple>();
  if (t.size() != 2) throw std::invalid_argument("feedforward: expected None or (offset, map)");
  return model::FeedForward{t[0].cast<Eigen::VectorXd>(), t[1].cast<Eigen::MatrixXd>()};
}

model::LinearRegulator regulator(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd K, std::string name, std::vector<std::string> states,
                                 Box references, Eigen::MatrixXd equilibrium_map, std::vector<std::variant<Eigen::Index, std::string>> tracked,
                                 ProductSet initial, const py::object& initial_shift, std::optional<ProductSet> constraints,
                                 std::optional<Eigen::VectorXd> equilibrium_offset, std::optional<Eigen::MatrixXd> E,
                                 const py::object& disturbance, const py::object& feedforward) {
  const reach::SetpointMode sets = mode_sets({std::move(name), std::move(states), std::move(references), std::move(equilibrium_map),
                                              std::move(tracked), std::move(initial), initial_shift, std::move(constraints),
                                              std::move(equilibrium_offset)});
  model::LinearPlant plant{std::move(A), std::move(B), E ? std::move(*E) : Eigen::MatrixXd(sets.state_dim(), 0), disturbance_pieces(disturbance)};
  if (!E && !plant.disturbance.empty()) throw model::PlantError("E", "a disturbance needs its input matrix E (n x d)");
  const model::StateFeedback gain{std::move(K), feedforward_of(feedforward)};
  const py::gil_scoped_release release;
  return model::regulator_mode(plant, gain, sets);
}

void bind_gains(py::module_& m) {
  py::class_<model::LqrResult>(m, "LqrResult", "An LQR gain: u = -K x with A - B K proven Hurwitz.")
      .def_readonly("K", &model::LqrResult::K, "m_u x n")
      .def_readonly("P", &model::LqrResult::P, "the stabilising solution of the Riccati equation (n x n)")
      .def_readonly("relative_residual", &model::LqrResult::relative_residual,
                    "|A'P + PA - PBR^-1B'P + Q|_F / max(1, |P|_F), in floating point")
      .def_readonly("sign_iterations", &model::LqrResult::sign_iterations)
      .def_property_readonly("closed_loop", [](const model::LqrResult& r) { return hurwitz_dict(r.closed_loop); },
                             "the Hurwitz proof of A - B K: {status, reason, abscissa_estimate}");
  m.def(
      "lqr",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
        const py::gil_scoped_release release;
        return model::lqr(A, B, Q, R);
      },
      py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"),
      "The continuous-time LQR gain (model::lqr: Hamiltonian sign function, Newton-Kleinman refinement).\n"
      "ValueError for bad dimensions, Q not PSD, R not PD, or a plant that is not stabilisable/detectable.");
  m.def(
      "place_poles",
      [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const std::vector<std::complex<double>>& poles) {
        return model::place_poles(A, B, poles);
      },
      py::arg("A"), py::arg("B"), py::arg("poles"),
      "K (1 x n) with eig(A - B K) = poles, by Ackermann's formula (one input only; complex poles in conjugate pairs).");
}

void bind_regulator(py::module_& m) {
  py::class_<model::LinearRegulator>(m, "LinearRegulator", "A mode computed from a linear plant and a gain (regulator_mode).")
      .def_readonly("mode", &model::LinearRegulator::mode, "the SetpointMode, ready for a Library")
      .def_property_readonly("feedforward",
                             [](const model::LinearRegulator& r) { return py::make_tuple(r.feedforward.offset, r.feedforward.map); },
                             "(offset, map): u*(r) = offset + map r, as given or computed (minimum norm)")
      .def_readonly("closed_loop", &model::LinearRegulator::closed_loop, "A - B K (n x n), rounded to nearest")
      .def_property_readonly("hurwitz", [](const model::LinearRegulator& r) { return hurwitz_dict(r.hurwitz); },
                             "the Hurwitz proof of (A - B K) on the tracked coordinates")
      .def_readonly("closed_loop_rounding", &model::LinearRegulator::closed_loop_rounding,
                    "bound of the entrywise rounding of (A - B K)_TT (0: exact)")
      .def_readonly("equilibrium_residual", &model::LinearRegulator::equilibrium_residual,
                    "bound of the equilibrium residual c(r) over R_i (0: exact)")
      .def_readonly("report", &model::LinearRegulator::report, "what was computed, one line per fact (as `switchyard check` prints)")
      .def("__repr__", [](const model::LinearRegulator& r) { return fmt::format("LinearRegulator(mode=\"{}\")", r.mode.name); });
  m.def("regulator_mode", &regulator, py::arg("A"), py::arg("B"), py::arg("K"), py::kw_only(), py::arg("name"), py::arg("states"),
        py::arg("references"), py::arg("equilibrium_map"), py::arg("tracked"), py::arg("initial"), py::arg("initial_shift") = "equilibrium",
        py::arg("constraints") = py::none(), py::arg("equilibrium_offset") = py::none(), py::arg("E") = py::none(),
        py::arg("disturbance") = py::none(), py::arg("feedforward") = py::none(),
        "The mode of the plant x' = A x + B u + E w under u = u*(r) - K (x - x*(r)) (model::regulator_mode, the\n"
        "[mode.plant] of a library file): A - B K over the tracked coordinates, proven Hurwitz; x*(r) checked to be an\n"
        "equilibrium; rounding bounded soundly and carried as disturbance. The other keywords are SetpointMode's;\n"
        "disturbance is the bound of w (in R^d, with E n x d); feedforward (offset, map) or None (computed).\n"
        "PlantError (a ValueError; e.field names the input) when it cannot give a mode.");
}

}  // namespace

void bind_model(py::module_& m) {
  static py::exception<model::PlantError> plant_error(m, "PlantError", PyExc_ValueError);
  plant_error.doc() = "A plant, gain or mode description that cannot give a mode: str(e) is 'field: message'; e.field names the input.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const model::PlantError& e) {
      py::object err = py::handle(plant_error.ptr())(e.what());
      err.attr("field") = e.field();
      PyErr_SetObject(plant_error.ptr(), err.ptr());
    }
  });
  bind_gains(m);
  bind_regulator(m);
}

}  // namespace switchyard::python
