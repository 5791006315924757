// Modes and mode libraries for Python: SetpointMode (built from numpy arrays or read from a
// file), Library (graph::ModeLibrary) with load_library / .save, validated as the loader
// validates a file.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include <switchyard/graph/library.hpp>
#include <switchyard/reach/setpoint_mode.hpp>

#include "bindings.hpp"
#include "mode_sets.hpp"

namespace py = pybind11;

namespace switchyard::python {

using reach::SetpointMode;

namespace {

/// Coordinates given by name (from `states`) or by index.
std::vector<Eigen::Index> coordinates(const std::vector<std::variant<Eigen::Index, std::string>>& given,
                                      const std::vector<std::string>& states, const char* field) {
  std::vector<Eigen::Index> out;
  for (const auto& g : given) {
    if (const auto* i = std::get_if<Eigen::Index>(&g)) {
      out.push_back(*i);
      continue;
    }
    const std::string& name = std::get<std::string>(g);
    const auto it = std::find(states.begin(), states.end(), name);
    if (it == states.end()) {
      throw std::invalid_argument(fmt::format("{}: \"{}\" is not a state (states: {})", field, name, fmt::join(states, ", ")));
    }
    out.push_back(static_cast<Eigen::Index>(it - states.begin()));
  }
  return out;
}

}  // namespace

std::vector<reach::DisturbancePiece> disturbance_pieces(const py::object& given) {
  std::vector<reach::DisturbancePiece> out;
  if (given.is_none()) return out;
  const auto as_zonotope = [](const py::handle& s) -> Zonotope {
    if (py::isinstance<Box>(s)) return to_zonotope(s.cast<Box>());
    if (py::isinstance<Zonotope>(s)) return s.cast<Zonotope>();
    throw std::invalid_argument(fmt::format("disturbance: expected a Zonotope or a Box, found {}", py::str(py::type::of(s)).cast<std::string>()));
  };
  if (py::isinstance<Box>(given) || py::isinstance<Zonotope>(given)) {
    out.push_back({std::numeric_limits<double>::infinity(), as_zonotope(given)});
    return out;
  }
  for (const py::handle piece : given) {
    const auto t = piece.cast<py::tuple>();
    if (t.size() != 2) throw std::invalid_argument("disturbance: expected (until, set) pairs");
    out.push_back({t[0].cast<double>(), as_zonotope(t[1])});
  }
  return out;
}

SetpointMode mode_sets(ModeSets f) {
  const auto n = static_cast<Eigen::Index>(f.states.size());
  SetpointMode mode{std::move(f.name),
                    f.states,
                    std::move(f.references),
                    f.equilibrium_offset.value_or(Eigen::VectorXd::Zero(n)),
                    std::move(f.equilibrium_map),
                    coordinates(f.tracked, f.states, "tracked"),
                    {},
                    std::move(f.initial),
                    Eigen::MatrixXd(),
                    f.constraints ? std::move(*f.constraints) : ProductSet(n),
                    };
  if (py::isinstance<py::str>(f.initial_shift)) {
    const auto s = f.initial_shift.cast<std::string>();
    if (s == "equilibrium") {
      mode.initial_shift = mode.equilibrium_map;
    } else if (s == "fixed") {
      mode.initial_shift = Eigen::MatrixXd::Zero(mode.equilibrium_map.rows(), mode.equilibrium_map.cols());
    } else {
      throw std::invalid_argument(fmt::format("initial_shift: expected \"equilibrium\", \"fixed\" or an n x m matrix, found \"{}\"", s));
    }
  } else {
    mode.initial_shift = f.initial_shift.cast<Eigen::MatrixXd>();
  }
  return mode;
}

namespace {

SetpointMode make_mode(std::string name, std::vector<std::string> states, Box references, Eigen::MatrixXd equilibrium_map,
                       std::vector<std::variant<Eigen::Index, std::string>> tracked, Eigen::MatrixXd A, Eigen::MatrixXd B,
                       const py::object& disturbance, ProductSet initial, const py::object& initial_shift,
                       std::optional<ProductSet> constraints, std::optional<Eigen::VectorXd> equilibrium_offset) {
  SetpointMode mode = mode_sets({std::move(name), std::move(states), std::move(references), std::move(equilibrium_map), std::move(tracked),
                                 std::move(initial), initial_shift, std::move(constraints), std::move(equilibrium_offset)});
  mode.dynamics = {std::move(A), std::move(B), disturbance_pieces(disturbance)};
  reach::validate(mode);
  return mode;
}

void bind_mode(py::module_& m) {
  py::class_<SetpointMode>(m, "SetpointMode",
                           "A control mode: a setpoint regulator whose closed-loop error e = x[tracked] - x*(r)[tracked] obeys\n"
                           "e' = A e + B w, w in the disturbance bound, with x*(r) = equilibrium_offset + equilibrium_map r.\n"
                           "The fields are those of a [[mode]] of a library file (docs/mode-library-format.md).")
      .def(py::init(&make_mode), py::arg("name"), py::arg("states"), py::arg("references"), py::arg("equilibrium_map"),
           py::arg("tracked"), py::arg("A"), py::arg("B"), py::arg("disturbance") = py::none(), py::arg("initial"),
           py::arg("initial_shift") = "equilibrium", py::arg("constraints") = py::none(), py::arg("equilibrium_offset") = py::none(),
           "Builds and validates a mode (ValueError naming the mode and the field when malformed).\n"
           "tracked: state names or indices; disturbance: None, a Box/Zonotope, or [(until, set), ...];\n"
           "initial: a ProductSet (S_i at r = 0); initial_shift: \"equilibrium\" (the set moves with r), \"fixed\", or an n x m array;\n"
           "constraints: a ProductSet of Box / HPolytope blocks (None: unconstrained).")
      .def_readonly("name", &SetpointMode::name)
      .def_readonly("states", &SetpointMode::state_names)
      .def_readonly("references", &SetpointMode::references)
      .def_property_readonly("equilibrium_offset", [](const SetpointMode& s) -> const Eigen::VectorXd& { return s.equilibrium_offset; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("equilibrium_map", [](const SetpointMode& s) -> const Eigen::MatrixXd& { return s.equilibrium_map; },
                             py::return_value_policy::reference_internal)
      .def_readonly("tracked", &SetpointMode::tracked)
      .def_property_readonly("A", [](const SetpointMode& s) -> const Eigen::MatrixXd& { return s.dynamics.A; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("B", [](const SetpointMode& s) -> const Eigen::MatrixXd& { return s.dynamics.B; },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("disturbance",
                             [](const SetpointMode& s) {
                               py::list out;
                               for (const auto& p : s.dynamics.disturbance) out.append(py::make_tuple(p.until, p.set));
                               return out;
                             },
                             "[(until, Zonotope), ...]")
      .def_readonly("initial", &SetpointMode::initial_base, "S_i at r = 0 (S_i(r) = initial + {initial_shift r})")
      .def_property_readonly("initial_shift", [](const SetpointMode& s) -> const Eigen::MatrixXd& { return s.initial_shift; },
                             py::return_value_policy::reference_internal)
      .def_readonly("constraints", &SetpointMode::constraints)
      .def_property_readonly("state_dim", &SetpointMode::state_dim)
      .def_property_readonly("reference_dim", &SetpointMode::reference_dim)
      .def("equilibrium", &SetpointMode::equilibrium, py::arg("r"), "x*(r)")
      .def("__repr__", [](const SetpointMode& s) {
        return fmt::format("SetpointMode(\"{}\", states={}, references={})", s.name, s.state_dim(), s.reference_dim());
      });
}

graph::ModeLibrary make_library(std::vector<std::string> states, std::vector<SetpointMode> modes, std::string name,
                                std::string description, std::optional<double> step, std::optional<double> horizon,
                                std::optional<int> max_order, std::optional<double> pair_horizon, bool product_cover) {
  graph::ModeLibrary lib;
  lib.name = std::move(name);
  lib.description = std::move(description);
  lib.states = std::move(states);
  lib.modes = std::move(modes);
  if (step) lib.analysis.tube.step = *step;
  if (horizon) lib.analysis.tube.horizon = *horizon;
  if (max_order) lib.analysis.tube.max_order = *max_order;
  if (pair_horizon) lib.analysis.pair_horizon = *pair_horizon;
  lib.analysis.product_cover = product_cover;
  // What load_library checks of a file, and the library invariants library_to_toml checks
  // (at least one mode, unique names, the same states everywhere).
  graph::validate_analysis(lib.analysis);
  for (const auto& mode : lib.modes) graph::validate_library_mode(mode, lib.analysis);
  (void)graph::library_to_toml(lib);
  return lib;
}

void bind_library_type(py::module_& m) {
  py::class_<graph::ModeLibrary>(m, "Library", "A mode library: modes over one state space and the analysis settings.")
      .def(py::init(&make_library), py::arg("states"), py::arg("modes"), py::arg("name") = "", py::arg("description") = "",
           py::arg("step") = py::none(), py::arg("horizon") = py::none(), py::arg("max_order") = py::none(),
           py::arg("pair_horizon") = py::none(), py::arg("product_cover") = false,
           "A library from modes built in Python, validated as load_library validates a file (ValueError otherwise).\n"
           "step, horizon, max_order, pair_horizon, product_cover: the [analysis] settings (None: the defaults).")
      .def_readonly("name", &graph::ModeLibrary::name)
      .def_readonly("description", &graph::ModeLibrary::description)
      .def_readonly("states", &graph::ModeLibrary::states)
      .def_property_readonly("modes", &graph::ModeLibrary::mode_names, "the mode names, in library order")
      .def(
          "mode", [](const graph::ModeLibrary& lib, const std::string& name) -> const SetpointMode& { return lib.modes[lib.index_of(name)]; },
          py::arg("name"), py::return_value_policy::reference_internal)
      .def("index_of", &graph::ModeLibrary::index_of, py::arg("name"))
      .def_property_readonly("step", [](const graph::ModeLibrary& l) { return l.analysis.tube.step; })
      .def_property_readonly("horizon", [](const graph::ModeLibrary& l) { return l.analysis.tube.horizon; })
      .def_property_readonly("max_order", [](const graph::ModeLibrary& l) { return l.analysis.tube.max_order; })
      .def_property_readonly("pair_horizon", [](const graph::ModeLibrary& l) { return l.analysis.pair_horizon; })
      .def_property_readonly("product_cover", [](const graph::ModeLibrary& l) { return l.analysis.product_cover; })
      .def(
          "save", [](const graph::ModeLibrary& lib, const std::filesystem::path& path) { graph::save_library(lib, path); }, py::arg("path"),
          "Writes the library file (all or nothing: a temporary file renamed over path).")
      .def("to_toml", &graph::library_to_toml, "The library file's text.")
      .def("__len__", [](const graph::ModeLibrary& lib) { return lib.modes.size(); })
      .def("__repr__", [](const graph::ModeLibrary& lib) {
        return fmt::format("Library(\"{}\", modes=[{}], states=[{}])", lib.name, fmt::join(lib.mode_names(), ", "), fmt::join(lib.states, ", "));
      });
  m.def(
      "load_library", [](const std::filesystem::path& path) { return graph::load_library(path); }, py::arg("path"),
      "Reads and validates a library file (LoadError with file:line:column otherwise).");
  m.def(
      "load_library_from_string",
      [](const std::string& text, const std::string& source_name) { return graph::load_library_from_string(text, source_name); },
      py::arg("text"), py::arg("source_name") = "<string>");
}

}  // namespace

void bind_library(py::module_& m) {
  bind_mode(m);
  bind_library_type(m);
}

}  // namespace switchyard::python
