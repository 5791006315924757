#pragma once
// The parts of the extension module switchyard._switchyard, one file each (python/src/*.cpp);
// module.cpp calls them in this order (later parts use the types of earlier ones).
#include <pybind11/pybind11.h>

namespace switchyard::python {

void bind_errors(pybind11::module_& m);    // C++ exceptions -> Python exceptions
void bind_sets(pybind11::module_& m);      // Box, Zonotope, Ball, HPolytope, ProductSet, operations
void bind_library(pybind11::module_& m);   // SetpointMode, Library, load_library
void bind_tube(pybind11::module_& m);      // mode_tube -> ModeTube
void bind_analyses(pybind11::module_& m);  // build_graph, Graph, plan, sweep, simulate
void bind_model(pybind11::module_& m);     // lqr, place_poles, regulator_mode
void bind_explain(pybind11::module_& m);   // explain: one pair's verdict and what decided it
void bind_store(pybind11::module_& m);     // store_info, store_gc, StoreError
void bind_paper(pybind11::module_& m);     // paper: the helicopter example of Section 5

}  // namespace switchyard::python
