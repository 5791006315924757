// The sets of switchyard::sets for Python: Box, Zonotope, Ball, HPolytope, ProductSet and the
// operations of the C++ API under the same names. Arrays come in as anything numpy converts
// (copied once into the set, which owns its data); they go out as read-only numpy views of the
// set's own memory (kept alive by the set), so reading .generators of a large zonotope copies
// nothing.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include <fmt/format.h>

#include <switchyard/sets.hpp>

#include "bindings.hpp"

namespace py = pybind11;

namespace switchyard::python {

namespace {

std::string format_vector(const Eigen::VectorXd& v) {
  std::vector<double> x(v.data(), v.data() + v.size());
  return fmt::format("[{}]", fmt::join(x, ", "));
}

const char* boundary_name(Boundary b) { return b == Boundary::Open ? "Boundary.Open" : "Boundary.Closed"; }

ReductionMethod reduction_method(const std::string& name) {
  if (name == "girard") return ReductionMethod::Girard;
  if (name == "combastel") return ReductionMethod::Combastel;
  if (name == "pca") return ReductionMethod::Pca;
  throw std::invalid_argument(fmt::format("reduce_order: method must be \"girard\", \"combastel\" or \"pca\", found \"{}\"", name));
}

/// The vertices of a 2-D zonotope in counter-clockwise order, as a k x 2 array.
Eigen::MatrixXd vertex_array(const Zonotope& z) {
  if (z.dim() != 2) throw std::invalid_argument(fmt::format("vertices: expected a 2-D set, found dimension {}", z.dim()));
  const std::vector<Eigen::Vector2d> v = vertices_2d(z);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(v.size()), 2);
  for (std::size_t k = 0; k < v.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = v[k].transpose();
  return out;
}

/// A block of a product set from a Python set object (pybind11's variant caster needs
/// default-constructible alternatives, which the sets are not).
ProductSet::Block block_of(const py::handle& s) {
  if (py::isinstance<Box>(s)) return s.cast<Box>();
  if (py::isinstance<Ball>(s)) return s.cast<Ball>();
  if (py::isinstance<Zonotope>(s)) return s.cast<Zonotope>();
  if (py::isinstance<HPolytope>(s)) return s.cast<HPolytope>();
  throw std::invalid_argument(
      fmt::format("ProductSet.add: expected a Box, Ball, Zonotope or HPolytope, found {}", py::str(py::type::of(s)).cast<std::string>()));
}

py::object block_object(const ProductSet::Block& b) {
  return std::visit([](const auto& s) -> py::object { return py::cast(s); }, b);
}

void bind_set_types(py::module_& m) {
  py::enum_<Boundary>(m, "Boundary", "Whether a set includes its boundary (Open: every inequality strict).")
      .value("Closed", Boundary::Closed)
      .value("Open", Boundary::Open);

  py::class_<Box>(m, "Box", "The axis-aligned box {x : lower <= x <= upper}; +-inf bounds are unbounded sides.")
      .def(py::init<Eigen::VectorXd, Eigen::VectorXd, Boundary>(), py::arg("lower"), py::arg("upper"),
           py::arg("boundary") = Boundary::Closed)
      .def_static("unbounded", &Box::unbounded, py::arg("n"), "R^n as a box.")
      .def_property_readonly("lower", &Box::lower, py::return_value_policy::reference_internal)
      .def_property_readonly("upper", &Box::upper, py::return_value_policy::reference_internal)
      .def_property_readonly("dim", &Box::dim)
      .def_property_readonly("boundary", &Box::boundary)
      .def_property_readonly("center", &Box::center)
      .def_property_readonly("radius", &Box::radius)
      .def("is_bounded", py::overload_cast<>(&Box::is_bounded, py::const_))
      .def("__repr__", [](const Box& b) {
        return fmt::format("Box(lower={}, upper={}, boundary={})", format_vector(b.lower()), format_vector(b.upper()),
                           boundary_name(b.boundary()));
      });

  py::class_<Zonotope>(m, "Zonotope", "{center + G a : |a|_inf <= 1}; generators G is an n x g array (one column each).")
      .def(py::init([](Eigen::VectorXd c, std::optional<Eigen::MatrixXd> g) {
             if (!g) return Zonotope(std::move(c));
             return Zonotope(std::move(c), std::move(*g));
           }),
           py::arg("center"), py::arg("generators") = py::none())
      .def_property_readonly("center", &Zonotope::center, py::return_value_policy::reference_internal)
      .def_property_readonly("generators", &Zonotope::generators, py::return_value_policy::reference_internal)
      .def_property_readonly("dim", &Zonotope::dim)
      .def_property_readonly("num_generators", &Zonotope::num_generators)
      .def_property_readonly("order", &Zonotope::order)
      .def("__repr__", [](const Zonotope& z) {
        return fmt::format("Zonotope(dim={}, generators={}, center={})", z.dim(), z.num_generators(), format_vector(z.center()));
      });

  py::class_<Ball>(m, "Ball", "The Euclidean ball {x : |x - center|_2 <= radius}.")
      .def(py::init<Eigen::VectorXd, double, Boundary>(), py::arg("center"), py::arg("radius"), py::arg("boundary") = Boundary::Closed)
      .def_property_readonly("center", &Ball::center, py::return_value_policy::reference_internal)
      .def_property_readonly("radius", &Ball::radius)
      .def_property_readonly("dim", &Ball::dim)
      .def_property_readonly("boundary", &Ball::boundary)
      .def("__repr__", [](const Ball& b) {
        return fmt::format("Ball(center={}, radius={}, boundary={})", format_vector(b.center()), b.radius(), boundary_name(b.boundary()));
      });

  py::class_<HPolytope>(m, "HPolytope", "The polyhedron {x : A x <= b} (may be unbounded).")
      .def(py::init<Eigen::MatrixXd, Eigen::VectorXd, Boundary>(), py::arg("A"), py::arg("b"), py::arg("boundary") = Boundary::Closed)
      .def_property_readonly("A", &HPolytope::A, py::return_value_policy::reference_internal)
      .def_property_readonly("b", &HPolytope::b, py::return_value_policy::reference_internal)
      .def_property_readonly("dim", &HPolytope::dim)
      .def_property_readonly("num_constraints", &HPolytope::num_constraints)
      .def_property_readonly("boundary", &HPolytope::boundary)
      .def("__repr__", [](const HPolytope& p) {
        return fmt::format("HPolytope(dim={}, constraints={}, boundary={})", p.dim(), p.num_constraints(), boundary_name(p.boundary()));
      });

  py::class_<ProductSet>(m, "ProductSet",
                         "{x : x[coords_k] in set_k for every block k}; coordinates in no block are free (unbounded).")
      .def(py::init<Eigen::Index>(), py::arg("dim"))
      .def(
          "add", [](ProductSet& p, std::vector<Eigen::Index> coords, const py::object& set) -> ProductSet& {
            return p.add(std::move(coords), block_of(set));
          },
          py::arg("coords"), py::arg("set"), py::return_value_policy::reference_internal, "Adds a block; returns the product.")
      .def_property_readonly("dim", &ProductSet::dim)
      .def_property_readonly("blocks",
                             [](const ProductSet& p) {
                               py::list out;
                               for (const auto& b : p.blocks()) out.append(py::make_tuple(b.coords, block_object(b.set)));
                               return out;
                             },
                             "[(coords, set), ...]")
      .def("__repr__", [](const ProductSet& p) { return fmt::format("ProductSet(dim={}, blocks={})", p.dim(), p.blocks().size()); });
}

void bind_containment(py::module_& m) {
  py::enum_<Verdict>(m, "Verdict")
      .value("Contained", Verdict::Contained)
      .value("NotContained", Verdict::NotContained)
      .value("Unknown", Verdict::Unknown);
  py::class_<ContainmentResult>(m, "ContainmentResult")
      .def_readonly("verdict", &ContainmentResult::verdict)
      .def_readonly("exact", &ContainmentResult::exact, "whether the test decides exactly (else a sufficient test)")
      .def_readonly("witness", &ContainmentResult::witness, "a point of the inner set outside the outer one, when known")
      .def_readonly("method", &ContainmentResult::method)
      .def("holds", &ContainmentResult::holds, "verdict == Verdict.Contained")
      .def("__repr__", [](const ContainmentResult& r) {
        const char* v = r.verdict == Verdict::Contained ? "Contained" : r.verdict == Verdict::NotContained ? "NotContained" : "Unknown";
        return fmt::format("ContainmentResult(verdict=Verdict.{}, exact={}, method=\"{}\")", v, r.exact ? "True" : "False", r.method);
      });
  const char* doc = "Whether inner (a set or a point) lies in outer: a ContainmentResult (Contained / NotContained / Unknown).";
  // Set-in-set overloads first: pybind11 tries overloads in order, and a set never converts to
  // an array, so a point only reaches the point overloads.
  m.def("contains", py::overload_cast<const Box&, const Zonotope&>(&contains), py::arg("outer"), py::arg("inner"), doc);
  m.def("contains", py::overload_cast<const Box&, const Box&>(&contains), py::arg("outer"), py::arg("inner"));
  m.def("contains", py::overload_cast<const HPolytope&, const Zonotope&>(&contains), py::arg("outer"), py::arg("inner"));
  m.def("contains", [](const Ball& o, const Zonotope& z) { return contains(o, z); }, py::arg("outer"), py::arg("inner"));
  m.def("contains", [](const ProductSet& o, const Zonotope& z) { return contains(o, z); }, py::arg("outer"), py::arg("inner"));
  m.def("contains", [](const Zonotope& o, const Zonotope& z) { return contains(o, z); }, py::arg("outer"), py::arg("inner"));
  m.def("contains", [](const Zonotope& o, const Box& b) { return contains(o, b); }, py::arg("outer"), py::arg("inner"));
  m.def("contains", [](const Box& o, const Eigen::VectorXd& x) { return contains(o, x); }, py::arg("outer"), py::arg("point"));
  m.def("contains", [](const Ball& o, const Eigen::VectorXd& x) { return contains(o, x); }, py::arg("outer"), py::arg("point"));
  m.def("contains", [](const HPolytope& o, const Eigen::VectorXd& x) { return contains(o, x); }, py::arg("outer"), py::arg("point"));
  m.def("contains", [](const Zonotope& o, const Eigen::VectorXd& x) { return contains(o, x); }, py::arg("outer"), py::arg("point"));
  m.def("contains", [](const ProductSet& o, const Eigen::VectorXd& x) { return contains(o, x); }, py::arg("outer"), py::arg("point"));
}

void bind_operations(py::module_& m) {
  m.def("minkowski_sum", py::overload_cast<const Zonotope&, const Zonotope&>(&minkowski_sum), py::arg("a"), py::arg("b"));
  m.def("minkowski_sum", py::overload_cast<const Zonotope&, const Box&>(&minkowski_sum), py::arg("a"), py::arg("b"));
  m.def("minkowski_sum", py::overload_cast<const Box&, const Box&>(&minkowski_sum), py::arg("a"), py::arg("b"));
  m.def("linear_map", [](const Eigen::MatrixXd& M, const Zonotope& z) { return linear_map(M, z); }, py::arg("M"), py::arg("z"),
        "M z as a zonotope (M is r x n).");
  m.def("linear_map", [](const Eigen::MatrixXd& M, const Box& b) { return linear_map(M, b); }, py::arg("M"), py::arg("z"));
  m.def("affine_map", [](const Eigen::MatrixXd& M, const Zonotope& z, const Eigen::VectorXd& t) { return affine_map(M, z, t); },
        py::arg("M"), py::arg("z"), py::arg("t"));
  m.def("translate", [](const Zonotope& z, const Eigen::VectorXd& t) { return translate(z, t); }, py::arg("z"), py::arg("t"));
  m.def("translate", [](const Box& b, const Eigen::VectorXd& t) { return translate(b, t); }, py::arg("z"), py::arg("t"));
  m.def("translate", [](const Ball& b, const Eigen::VectorXd& t) { return translate(b, t); }, py::arg("z"), py::arg("t"));
  m.def("translate", [](const HPolytope& p, const Eigen::VectorXd& t) { return translate(p, t); }, py::arg("z"), py::arg("t"));
  m.def("interval_hull", py::overload_cast<const Zonotope&>(&interval_hull), py::arg("z"), "The smallest box containing z.");
  m.def("interval_hull", py::overload_cast<const Ball&>(&interval_hull), py::arg("z"));
  m.def("support", [](const Zonotope& z, const Eigen::VectorXd& d) { return support(z, d); }, py::arg("z"), py::arg("d"),
        "h_Z(d) = max over x in Z of d . x");
  m.def("support", [](const Box& b, const Eigen::VectorXd& d) { return support(b, d); }, py::arg("z"), py::arg("d"));
  m.def("support", [](const Ball& b, const Eigen::VectorXd& d) { return support(b, d); }, py::arg("z"), py::arg("d"));
  m.def("support_point", [](const Zonotope& z, const Eigen::VectorXd& d) { return support_point(z, d); }, py::arg("z"), py::arg("d"));
  m.def(
      "reduce_order", [](const Zonotope& z, double order, const std::string& method) { return reduce_order(z, order, reduction_method(method)); },
      py::arg("z"), py::arg("order"), py::arg("method") = "girard",
      "An enclosing zonotope with at most order * dim generators (method: girard, combastel, pca).");
  m.def("vertices", &vertex_array, py::arg("z"), "The vertices of a 2-D zonotope, counter-clockwise, as a k x 2 array.");
  m.def("vertices", [](const Box& b) { return vertex_array(to_zonotope(b)); }, py::arg("z"));
  m.def("to_zonotope", &to_zonotope, py::arg("box"));
  m.def("halfspaces", py::overload_cast<const Box&>(&halfspaces), py::arg("z"));
  m.def("halfspaces", [](const Zonotope& z) { return halfspaces(z); }, py::arg("z"));
  m.def("project", py::overload_cast<const Zonotope&, const std::vector<Eigen::Index>&>(&project), py::arg("z"), py::arg("coords"),
        "The projection onto the coordinates `coords` (in that order).");
  m.def("project", py::overload_cast<const Box&, const std::vector<Eigen::Index>&>(&project), py::arg("z"), py::arg("coords"));
  m.def("project", py::overload_cast<const Ball&, const std::vector<Eigen::Index>&>(&project), py::arg("z"), py::arg("coords"));
}

}  // namespace

void bind_sets(py::module_& m) {
  bind_set_types(m);
  bind_containment(m);
  bind_operations(m);
}

}  // namespace switchyard::python
