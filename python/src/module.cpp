// SPDX-License-Identifier: BSD-3-Clause
#include "bindings.hpp"

#include <octoray/io.hpp>

PYBIND11_MODULE(octoray, module) {
  module.doc() = R"(octoray: occupancy octrees bit for bit OctoMap's, and multi-level surface maps.

Mapper builds a Tree from scans (numpy (N, 3) float32 points and an origin);
open_scans reads .graph / .bin / .ply / .xyz files; read_tree reads .ot / .bt;
MlsMap builds multi-level surface maps and their elevation layers.)";
  octoray::python::py::register_exception<octoray::IoError>(module, "IoError", PyExc_OSError);
  octoray::python::bind_mapper(module);
  octoray::python::bind_tree(module);
  octoray::python::bind_scans(module);
  octoray::python::bind_mls(module);
  octoray::python::bind_elevation(module);
}
