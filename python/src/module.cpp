// switchyard._switchyard: the C++ API of switchyard for Python (docs/python.md). The package
// switchyard (python/switchyard/__init__.py) re-exports it and adds switchyard.plot.
#include "bindings.hpp"

PYBIND11_MODULE(_switchyard, m) {
  m.doc() = "switchyard: mode switching synthesis for reachability specifications (Koo, Pappas, Sastry, HSCC 2001)";
  switchyard::python::bind_errors(m);
  switchyard::python::bind_sets(m);
  switchyard::python::bind_library(m);
  switchyard::python::bind_tube(m);
  switchyard::python::bind_analyses(m);
  switchyard::python::bind_model(m);
  switchyard::python::bind_explain(m);
  switchyard::python::bind_store(m);
  switchyard::python::bind_paper(m);
}
