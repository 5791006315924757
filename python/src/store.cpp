// The result store for Python: store_info and store_gc (`switchyard store info|gc`), and the
// StoreError / StoreFormatError exceptions that build_graph(store=...) raises for an unusable
// store.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <exception>
#include <filesystem>

#include <switchyard/graph/result_store.hpp>
#include <switchyard/graph/store_codec.hpp>

#include "bindings.hpp"

namespace py = pybind11;

namespace switchyard::python {

namespace {

graph::ResultStore open_existing(const std::filesystem::path& path, graph::ResultStore::Mode mode) {
  graph::ResultStore::Options o;
  o.mode = mode;
  return graph::ResultStore(path, o);
}

py::dict info_dict(const graph::StoreInfo& i) {
  py::dict d;
  d["file_bytes"] = i.file_bytes;
  d["modes"] = i.modes;
  d["settings"] = i.settings;
  d["tubes"] = i.tubes;
  d["pairs"] = i.pairs;
  d["tube_bytes"] = i.tube_bytes;
  d["pair_bytes"] = i.pair_bytes;
  py::list roots;
  for (const auto& r : i.roots) {
    py::dict root;
    root["label"] = r.label;
    root["settings"] = r.settings;
    root["modes"] = r.modes;
    root["written"] = r.written;
    roots.append(root);
  }
  d["roots"] = roots;
  py::dict unreachable;
  unreachable["tubes"] = i.unreachable_tubes;
  unreachable["pairs"] = i.unreachable_pairs;
  unreachable["modes"] = i.unreachable_modes;
  unreachable["settings"] = i.unreachable_settings;
  d["unreachable"] = unreachable;
  return d;
}

}  // namespace

void bind_store(py::module_& m) {
  static py::exception<graph::StoreError> store_error(m, "StoreError", PyExc_RuntimeError);
  static py::exception<graph::StoreFormatError> store_format_error(m, "StoreFormatError", PyExc_RuntimeError);
  store_error.doc() = "A result store that cannot be used: not a SQLite file, another application's, another version, or corrupt.";
  store_format_error.doc() = "A stored result this program cannot decode (rebuild_store=True replaces the store).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const graph::StoreError& e) {
      store_error(e.what());
    } catch (const graph::StoreFormatError& e) {
      store_format_error(e.what());
    }
  });
  m.def(
      "store_info",
      [](const std::filesystem::path& path, bool verify) {
        graph::ResultStore store = open_existing(path, graph::ResultStore::Mode::ReadOnly);
        graph::StoreInfo i;
        {
          const py::gil_scoped_release release;
          i = store.info(verify);
        }
        return info_dict(i);
      },
      py::arg("path"), py::kw_only(), py::arg("verify") = false,
      "What a result store holds, as `switchyard store info`: counts, payload sizes, roots, and what gc would delete.\n"
      "verify: also SQLite's integrity check and every row checksum (StoreError on the first failure).");
  m.def(
      "store_gc",
      [](const std::filesystem::path& path) {
        graph::ResultStore store = open_existing(path, graph::ResultStore::Mode::ReadWrite);
        graph::GcResult g;
        {
          const py::gil_scoped_release release;
          g = store.gc();
        }
        py::dict d;
        d["tubes"] = g.tubes;
        d["pairs"] = g.pairs;
        d["modes"] = g.modes;
        d["settings"] = g.settings;
        d["bytes_before"] = g.bytes_before;
        d["bytes_after"] = g.bytes_after;
        return d;
      },
      py::arg("path"), "Deletes the rows no root reaches and compacts the file, as `switchyard store gc`; returns the rows deleted.");
}

}  // namespace switchyard::python
