// SPDX-License-Identifier: BSD-3-Clause
#include "arrays.hpp"
#include "bindings.hpp"

#include <octoray/io.hpp>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>

namespace octoray::python {
namespace {

// The Python iterator open_scans returns: one scan read per step, without the GIL.
class ScanIterator {
 public:
  explicit ScanIterator(std::unique_ptr<ScanSource> source) : source_(std::move(source)) {}

  py::tuple next() {
    if (!source_) throw py::stop_iteration();
    std::optional<Scan> scan;
    {
      py::gil_scoped_release release;
      scan = source_->next();
    }
    if (!scan) {
      source_.reset();  // closes the file
      throw py::stop_iteration();
    }
    auto origin = py::array_t<float>(3, scan->origin_world.data());
    return py::make_tuple(origin, points_to_array(std::move(scan->points_world)));
  }

  py::object size_hint() const {
    if (!source_) return py::none();
    const auto hint = source_->size_hint();
    return hint ? py::cast(*hint) : py::none();
  }

 private:
  std::unique_ptr<ScanSource> source_;
};

ScanIterator open_scans(const std::filesystem::path& path, const py::object& origin, const py::object& pose) {
  ScanSourceOptions options;
  if (!origin.is_none()) options.origin = to_vector3f(origin, "origin");
  if (!pose.is_none()) options.pose_file = pose.cast<std::filesystem::path>();
  py::gil_scoped_release release;
  return ScanIterator(open_scan_source(path, options));
}

}  // namespace

void bind_scans(py::module_& module) {
  py::class_<ScanIterator>(module, "ScanIterator", "Scans of a file, read one at a time; see open_scans.")
      .def("__iter__", [](ScanIterator& self) -> ScanIterator& { return self; }, "The iterator itself.")
      .def("__next__", &ScanIterator::next,
           "The next scan as (origin, points): a (3,) and an (N, 3) float32 array; StopIteration after the last.")
      .def_property_readonly("size_hint", &ScanIterator::size_hint,
                             "Scans in the file, when known without reading them all; else None.");

  module.def("open_scans", &open_scans, py::arg("path"), py::arg("origin") = py::none(), py::arg("pose") = py::none(),
             R"(Iterates the scans of a file as (origin, points) pairs, one scan read at a time.

origin is a (3,) float32 array, points an (N, 3) float32 array, both in the world frame,
ready for Mapper.insert. The reader goes by the extension:
  .graph  OctoMap's ScanGraph, posed exactly as graph2tree poses it;
  .bin    one KITTI-layout scan, posed by the line of poses.txt beside it that the file
          name's number picks;
  .ply    ascii or binary little endian x y z; .xyz  "x y z" text lines.
Points at exactly (0, 0, 0) in a .bin or .ply are no-returns and are dropped; NaN and Inf
points are passed on. For .ply and .xyz: origin (3 numbers) is the sensor position in
the scan's frame, default (0, 0, 0); pose is the path of a text file of a 4x4 row-major
T_world_sensor applied to the points and the origin. Raises octoray.IoError naming the
file and the line or byte offset for bad input.)");
}

}  // namespace octoray::python
