// SPDX-License-Identifier: BSD-3-Clause
#include "arrays.hpp"
#include "bindings.hpp"

#include <octoray/backend.hpp>

#include <string>

namespace octoray::python {
namespace {

Backend backend_from_name(const std::string& name) {
  if (const auto backend = parse_backend(name)) return *backend;
  std::string names = "auto";
  for (Backend backend : all_backends()) names += ", " + std::string(to_string(backend));
  throw py::value_error("backend: unknown '" + name + "'; expected one of " + names);
}

py::dict stats_dict(const InsertStats& stats) {
  py::dict dict;
  dict["scans"] = stats.scans;
  dict["points"] = stats.points;
  dict["rays"] = stats.rays;
  dict["ray_steps"] = stats.ray_steps;
  dict["dropped_rays"] = stats.dropped_rays;
  dict["non_finite_points"] = stats.non_finite_points;
  dict["voxel_updates"] = stats.voxel_updates;
  dict["traverse_s"] = stats.traverse_s;
  dict["merge_s"] = stats.merge_s;
  dict["device_traverse_s"] = stats.device_traverse_s;
  dict["device_compact_s"] = stats.device_compact_s;
  return dict;
}

std::shared_ptr<MapperState> make_mapper(double resolution, double max_range, const std::string& backend,
                                         int threads, double prob_hit, double prob_miss, double clamp_min,
                                         double clamp_max, double occupancy_threshold, int device) {
  MapConfig config;
  config.resolution_m = resolution;
  config.max_range_m = max_range;
  config.prob_hit = prob_hit;
  config.prob_miss = prob_miss;
  config.clamp_min = clamp_min;
  config.clamp_max = clamp_max;
  config.occupancy_threshold = occupancy_threshold;
  MapperOptions options;
  options.backend = backend_from_name(backend);
  options.threads = threads;
  options.device_index = device;
  return std::make_shared<MapperState>(config, options);
}

void insert(MapperState& state, const py::handle& points, const py::handle& origin) {
  Scan scan;
  scan.points_world = to_points_f(points, "points");
  scan.origin_world = to_vector3f(origin, "origin");
  py::gil_scoped_release release;
  std::lock_guard lock(state.mutex);
  state.mapper.insert(scan);
}

}  // namespace

void bind_mapper(py::module_& module) {
  py::class_<MapperState, std::shared_ptr<MapperState>>(module, "Mapper", R"(Builds an occupancy octree from scans.

The tree is node for node the one octomap::OcTree::insertPointCloud(points, origin,
max_range) builds (lazy_eval off, discretize off): files written from it are
byte-identical to OctoMap's (and to `octoray map`'s for the same scans).

Rays are traversed on `backend` ("auto", "serial", "tbb" or "vulkan"; "auto" takes a
Vulkan GPU when there is one, else "tbb") with `threads` worker threads (0: all cores).
Probabilities are OctoMap's defaults (graph2tree's -sensor and -clamping).

Example:
    mapper = octoray.Mapper(resolution=0.2, max_range=30.0)
    for origin, points in octoray.open_scans("scans.graph"):
        mapper.insert(points, origin)
    mapper.tree.write("map.bt")
)")
      .def(py::init(&make_mapper), py::arg("resolution") = 0.1, py::arg("max_range") = -1.0,
           py::arg("backend") = "auto", py::arg("threads") = 0, py::arg("prob_hit") = 0.7, py::arg("prob_miss") = 0.4,
           py::arg("clamp_min") = 0.1192, py::arg("clamp_max") = 0.971, py::arg("occupancy_threshold") = 0.5,
           py::arg("device") = -1,
           R"(A Mapper with an empty tree.

resolution: voxel edge in metres. max_range: rays longer than this (metres) are cut
there and give no occupied end point; negative: unlimited. backend: "auto", "serial",
"tbb" or "vulkan". threads: worker threads (0: all cores). prob_hit, prob_miss,
clamp_min, clamp_max, occupancy_threshold: probabilities as in OctoMap. device: the
Vulkan device (see `octoray devices`); -1 picks the best usable one.

Raises ValueError for a parameter out of range or an unknown backend, RuntimeError when
the backend cannot run here (saying why).)")
      .def("insert", &insert, py::arg("points"), py::arg("origin"),
           R"(Inserts one scan: rays from `origin` to each of `points`, in the world frame.

points: an (N, 3) float32 array (float64 is rounded to float32, any strides are
accepted). NaN and Inf points are skipped and counted in `stats`. origin: the sensor
position, 3 finite numbers. Raises TypeError for another dtype, ValueError for another
shape or a non-finite origin; a refused call leaves the map unchanged. Runs without the
GIL.)")
      .def("flush", [](MapperState& state) {
             py::gil_scoped_release release;
             std::lock_guard lock(state.mutex);
             state.mapper.flush();
           },
           "Finishes a pending merge (the vulkan backend merges a scan during the next insert).")
      .def_property_readonly("tree", [](std::shared_ptr<MapperState> state) { return TreeHandle(std::move(state)); },
                             "The map as a Tree: a live view, every inserted scan merged when it is read.")
      .def_property_readonly("stats", [](MapperState& state) {
             std::lock_guard lock(state.mutex);
             return stats_dict(state.mapper.stats());
           },
           "Counters of every inserted scan as a dict: scans, points, rays, ray_steps, dropped_rays, "
           "non_finite_points, voxel_updates, and stage times traverse_s, merge_s (and the Vulkan "
           "device times), in seconds.")
      .def_property_readonly("backend", [](const MapperState& state) { return std::string(to_string(state.mapper.backend())); },
                             "The backend in use (\"auto\" resolved).")
      .def_property_readonly("resolution", [](const MapperState& state) { return state.mapper.config().resolution_m; },
                             "Voxel edge in metres.")
      .def_property_readonly("max_range", [](const MapperState& state) { return state.mapper.config().max_range_m; },
                             "Maximum range in metres (negative: unlimited).")
      .def("__repr__", [](const MapperState& state) {
        return "octoray.Mapper(resolution=" + std::to_string(state.mapper.config().resolution_m) + ", backend='" +
               std::string(to_string(state.mapper.backend())) + "')";
      });

  module.def("backends", [] {
    py::list names;
    for (Backend backend : all_backends())
      if (backend_available(backend)) names.append(std::string(to_string(backend)));
    return names;
  }, "Names of the backends that can run on this machine.");
}

}  // namespace octoray::python
