// SPDX-License-Identifier: BSD-3-Clause
#include "arrays.hpp"
#include "bindings.hpp"
#include "leaf_columns.hpp"

#include <octoray/io.hpp>
#include <octoray/ray_cast.hpp>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

namespace octoray::python {
namespace {

// OctoMap's convention: a depth of 0 means the finest level.
int checked_depth(int depth) {
  if (depth < 0 || depth > kTreeDepth)
    throw py::value_error("depth: expected 0 to 16 (0 means 16), got " + std::to_string(depth));
  return depth == 0 ? kTreeDepth : depth;
}

py::tuple search(const TreeHandle& tree, const py::handle& points, int depth) {
  const std::vector<Eigen::Vector3d> queries = to_points_d(points, "points");
  const int max_depth = checked_depth(depth);
  auto log_odds = py::array_t<float>(static_cast<py::ssize_t>(queries.size()));
  auto known = py::array_t<bool>(static_cast<py::ssize_t>(queries.size()));
  float* log_odds_out = log_odds.mutable_data();
  bool* known_out = known.mutable_data();
  {
    py::gil_scoped_release release;
    tree.read([&](const Octree& octree) {
      for (std::size_t i = 0; i < queries.size(); ++i) {
        const auto hit = octree.search(queries[i], max_depth);
        known_out[i] = hit.has_value();
        log_odds_out[i] = hit ? hit->log_odds : std::numeric_limits<float>::quiet_NaN();
      }
    });
  }
  return py::make_tuple(log_odds, known);
}

py::array_t<double> probability(const TreeHandle& tree, const py::handle& points) {
  const std::vector<Eigen::Vector3d> queries = to_points_d(points, "points");
  auto result = py::array_t<double>(static_cast<py::ssize_t>(queries.size()));
  double* out = result.mutable_data();
  py::gil_scoped_release release;
  tree.read([&](const Octree& octree) {
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const auto hit = octree.search(queries[i]);
      out[i] = hit ? octoray::probability(hit->log_odds) : std::numeric_limits<double>::quiet_NaN();
    }
  });
  return result;
}

py::tuple cast_rays(const TreeHandle& tree, const py::handle& origins, const py::handle& directions, double max_range,
                    bool ignore_unknown, int threads) {
  if (std::isnan(max_range)) throw py::value_error("max_range: must be a number (negative: unlimited)");
  if (threads < 0) throw py::value_error("threads: expected 0 (all cores) or more, got " + std::to_string(threads));
  const std::vector<Ray> rays = to_rays(origins, directions);
  const auto n = static_cast<py::ssize_t>(rays.size());
  auto hit = py::array_t<bool>(n);
  auto end_points = py::array_t<float>({n, py::ssize_t{3}});
  auto has_end = py::array_t<bool>(n);
  bool* hit_out = hit.mutable_data();
  float* end_out = end_points.mutable_data();
  bool* has_end_out = has_end.mutable_data();
  {
    py::gil_scoped_release release;
    std::vector<RayHit> hits;
    RayCaster caster(threads);
    tree.read([&](const Octree& octree) { caster.cast(octree, rays, ignore_unknown, max_range, hits); });
    for (std::size_t i = 0; i < hits.size(); ++i) {
      hit_out[i] = hits[i].hit;
      has_end_out[i] = hits[i].has_end;
      for (int axis = 0; axis < 3; ++axis)
        end_out[3 * i + axis] = hits[i].has_end ? hits[i].end_m[axis] : std::numeric_limits<float>::quiet_NaN();
    }
  }
  return py::make_tuple(hit, end_points, has_end);
}

std::optional<Eigen::Vector3d> optional_corner(const py::object& corner, const char* what) {
  if (corner.is_none()) return std::nullopt;
  return to_vector3f(corner, what).cast<double>();
}

py::dict leaves(const TreeHandle& tree, const py::object& bbx_min, const py::object& bbx_max, int depth) {
  const LeafQuery query{optional_corner(bbx_min, "bbx_min"), optional_corner(bbx_max, "bbx_max"), checked_depth(depth)};
  LeafColumns columns;
  {
    py::gil_scoped_release release;
    tree.read([&](const Octree& octree) { columns = collect_leaves(octree, query); });
  }
  const auto n = static_cast<py::ssize_t>(columns.log_odds.size());
  py::dict result;
  auto centres = py::array_t<double>({n, py::ssize_t{3}});
  std::copy(columns.centres_m.begin(), columns.centres_m.end(), centres.mutable_data());
  result["centres"] = centres;
  result["sizes"] = py::array_t<double>(n, columns.sizes_m.data());
  result["log_odds"] = py::array_t<float>(n, columns.log_odds.data());
  result["depths"] = py::array_t<uint8_t>(n, columns.depths.data());
  return result;
}

LogOddsParams params_of(double prob_hit, double prob_miss, double clamp_min, double clamp_max,
                        double occupancy_threshold) {
  MapConfig config;
  config.prob_hit = prob_hit;
  config.prob_miss = prob_miss;
  config.clamp_min = clamp_min;
  config.clamp_max = clamp_max;
  config.occupancy_threshold = occupancy_threshold;
  validate(config);
  return to_log_odds(config);
}

}  // namespace

void bind_tree(py::module_& module) {
  py::class_<TreeHandle>(module, "Tree", R"(An occupancy octree of 16 levels, node for node OctoMap's OcTree.

Get one from `Mapper.tree` (a live view of the mapper's map) or `octoray.read_tree(path)`.
Queries take (N, 3) arrays of points in metres (float32 or float64) and return arrays.)")
      .def("search", &search, py::arg("points"), py::arg("depth") = 16,
           R"(Looks up the node at each point, as OcTree::search(point, depth).

Returns (log_odds, known): a float32 array of the node's log-odds (NaN where unknown)
and a bool array, True where the point lies in a known node. depth: deepest level
looked at (0 or 16: the finest).)")
      .def("probability", &probability, py::arg("points"),
           "Occupancy probability at each point (OcTreeNode::getOccupancy), a float64 array; NaN where unknown.")
      .def("cast_rays", &cast_rays, py::arg("origins"), py::arg("directions"), py::arg("max_range") = -1.0,
           py::arg("ignore_unknown") = false, py::arg("threads") = 0,
           R"(Casts each ray as OcTree::castRay(origin, direction, end, ignore_unknown, max_range).

origins, directions: (N, 3) float32 arrays (float64 is converted to float, as OctoMap's
point3d holds it); a direction need not be unit length. A ray walks from its origin's voxel
to the first occupied voxel; it stops without a hit at an unknown voxel (unless
ignore_unknown), beyond max_range metres (negative: unlimited) or at the edge of the key
range. Returns (hit, end_points, has_end): hit (N,) bool, castRay's return value;
end_points (N, 3) float32, castRay's `end` (the centre of the voxel where the walk stopped;
NaN where castRay sets no end); has_end (N,) bool, False where castRay sets no end: the
origin is outside the key range, or the direction is zero and the origin's voxel is free
(or unknown, with ignore_unknown). Runs on `threads` threads (0: all cores) without the
GIL. Raises TypeError for another dtype, ValueError for another shape, rows of different
counts or a NaN or Inf coordinate.)")
      .def("leaves", &leaves, py::arg("bbx_min") = py::none(), py::arg("bbx_max") = py::none(),
           py::arg("depth") = 16,
           R"(The leaves in pre-order, as OcTree::begin_leafs_bbx(bbx_min, bbx_max, depth).

Returns a dict of arrays, one row a leaf: "centres" (M, 3) float64 metres, "sizes" (M,)
edge in metres, "log_odds" (M,) float32, "depths" (M,) uint8. Nodes at `depth` count as
leaves (their value is the max of their children). bbx_min / bbx_max (3 numbers each,
either may be None for no limit on that side) keep the leaves whose node overlaps the
box; a corner outside the tree's key range gives no leaves.)")
      .def("write", [](const TreeHandle& tree, const std::filesystem::path& path) {
             py::gil_scoped_release release;
             tree.read([&](const Octree& octree) { write_tree(octree, path); });
           },
           py::arg("path"),
           R"(Writes the tree by the path's extension: ".bt" (max-likelihood, pruned; the bytes
OcTree::writeBinary writes) or ".ot" (full log-odds; the bytes of OcTree::write).
Written to a temporary file and renamed into place; raises octoray.IoError on failure.)")
      .def_property_readonly("resolution", [](const TreeHandle& tree) {
             return tree.read([](const Octree& octree) { return octree.resolution_m(); });
           }, "Voxel edge in metres.")
      .def_property_readonly("node_count", [](const TreeHandle& tree) {
             return tree.read([](const Octree& octree) { return octree.node_count(); });
           }, "Number of nodes, as OcTree::size().")
      .def_property_readonly("leaf_count", [](const TreeHandle& tree) {
             return tree.read([](const Octree& octree) { return octree.leaf_count(); });
           }, "Number of leaves.")
      .def_property_readonly("memory_bytes", [](const TreeHandle& tree) {
             return tree.read([](const Octree& octree) { return octree.memory_bytes(); });
           }, "Bytes held by the node pools.")
      .def_property_readonly("occupancy_threshold", [](const TreeHandle& tree) {
             return tree.read([](const Octree& octree) { return octree.params().occupied; });
           }, "Log-odds at and above which a node is occupied.")
      .def_property_readonly("bounds", [](const TreeHandle& tree) -> py::object {
             const auto bounds = tree.read([](const Octree& octree) { return octree.metric_bounds(); });
             if (!bounds) return py::none();
             return py::make_tuple(py::array_t<double>(3, bounds->min_m.data()),
                                   py::array_t<double>(3, bounds->max_m.data()));
           }, "(min, max) corners of all leaves in metres, or None for an empty tree.")
      .def("__eq__", [](const TreeHandle& a, const TreeHandle& b) {
             return a.read([&](const Octree& x) { return b.read([&](const Octree& y) { return x == y; }); });
           }, "Same structure and bitwise-equal log-odds.");

  module.def("read_tree", [](const std::filesystem::path& path, double prob_hit, double prob_miss, double clamp_min,
                             double clamp_max, double occupancy_threshold) {
               const LogOddsParams params = params_of(prob_hit, prob_miss, clamp_min, clamp_max, occupancy_threshold);
               py::gil_scoped_release release;
               return TreeHandle(read_tree(path, params));
             },
             py::arg("path"), py::arg("prob_hit") = 0.7, py::arg("prob_miss") = 0.4, py::arg("clamp_min") = 0.1192,
             py::arg("clamp_max") = 0.971, py::arg("occupancy_threshold") = 0.5,
             R"(Reads an OctoMap .ot or .bt file (told apart by its first line) as a Tree.

A .bt stores no values: its leaves take the clamp_min / clamp_max log-odds of the given
probabilities. Raises octoray.IoError naming the file and the place for bad input.)");
}

}  // namespace octoray::python
