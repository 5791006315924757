// C++ exceptions as Python exceptions, with the same messages. pybind11 already maps
// std::invalid_argument to ValueError and std::runtime_error to RuntimeError; the documented
// error types of switchyard get Python classes of their own (subclasses of those), and a
// library file error keeps its position as attributes.
#include <exception>

#include <switchyard/graph/library.hpp>
#include <switchyard/graph/output_file.hpp>
#include <switchyard/reach/cancelled.hpp>
#include <switchyard/sets/limits.hpp>

#include "bindings.hpp"

namespace py = pybind11;

namespace switchyard::python {

void bind_errors(py::module_& m) {
  // The exception objects live as long as the module (pybind11's documented pattern).
  static py::exception<graph::LoadError> load_error(m, "LoadError", PyExc_ValueError);
  static py::exception<SizeLimitError> size_limit_error(m, "SizeLimitError", PyExc_ValueError);
  static py::exception<graph::OutputError> output_error(m, "OutputError", PyExc_OSError);
  static py::exception<reach::Cancelled> cancelled(m, "Cancelled", PyExc_RuntimeError);
  load_error.doc() = "A malformed library file: str(e) is 'file:line:column: field: what was expected'; "
                     "the parts are e.file, e.line, e.column, e.field, e.expected.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const graph::LoadError& e) {
      py::object err = py::handle(load_error.ptr())(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("column") = e.column();
      err.attr("field") = e.field();
      err.attr("expected") = e.expected();
      PyErr_SetObject(load_error.ptr(), err.ptr());
    } catch (const SizeLimitError& e) {
      size_limit_error(e.what());
    } catch (const graph::OutputError& e) {
      output_error(e.what());
    } catch (const reach::Cancelled& e) {
      cancelled(e.what());
    }
  });
}

}  // namespace switchyard::python
