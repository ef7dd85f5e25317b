// SPDX-License-Identifier: BSD-3-Clause
#include "bindings.hpp"

#include <octoray/io.hpp>

PYBIND11_MODULE(octoray, module) {
  module.doc() = R"(octoray: occupancy octrees bit for bit OctoMap's, and multi-level surface maps.

Mapper builds a Tree from scans (numpy (N, 3) float32 points and an origin);
open_scans reads .graph / .bin / .ply / .xyz files; read_tree reads .ot / .bt;
MlsMap builds multi-level surface maps and their elevation layers.)";
  const auto io_error = octoray::python::py::register_exception<octoray::IoError>(module, "IoError", PyExc_OSError);
  io_error.attr("__doc__") =
      "A file could not be read or written (missing, unreadable, malformed); the message names the file and, "
      "for bad content, the place. A subclass of OSError.";
  octoray::python::bind_mapper(module);
  octoray::python::bind_tree(module);
  octoray::python::bind_scans(module);
  octoray::python::bind_mls(module);
  octoray::python::bind_elevation(module);
}
