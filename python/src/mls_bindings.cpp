// SPDX-License-Identifier: BSD-3-Clause
#include "arrays.hpp"
#include "bindings.hpp"

#include <octoray/elevation.hpp>
#include <octoray/mls.hpp>
#include <octoray/mls_io.hpp>
#include <pybind11/stl/filesystem.h>
#include <octoray/traversability.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <string>

namespace octoray::python {
namespace {

// An MlsMap and the lock that keeps its GIL-free calls to one thread at a time.
struct MlsState {
  explicit MlsState(MlsMap map_in) : map(std::move(map_in)) {}
  MlsMap map;
  std::mutex mutex;
};

void require(bool ok, const char* field, const char* rule, double value) {
  if (!ok) throw py::value_error(std::string(field) + ": must be " + rule + ", got " + std::to_string(value));
}

std::shared_ptr<MlsState> make_mls(double resolution, double gap, double vertical, double gate_sigmas,
                                   double max_range, double robot_height, double sigma_at_zero, double sigma_per_range2) {
  require(std::isfinite(resolution) && resolution > 0, "resolution", "> 0", resolution);
  require(std::isfinite(gap) && gap >= 0, "gap", ">= 0", gap);
  require(std::isfinite(vertical) && vertical >= 0, "vertical", ">= 0", vertical);
  require(std::isfinite(gate_sigmas) && gate_sigmas > 0, "gate_sigmas", "> 0", gate_sigmas);
  require(std::isfinite(max_range), "max_range", "finite (negative: unlimited)", max_range);
  require(std::isfinite(robot_height) && robot_height > 0, "robot_height", "> 0", robot_height);
  require(std::isfinite(sigma_at_zero) && sigma_at_zero >= 0, "sigma_at_zero", ">= 0", sigma_at_zero);
  require(std::isfinite(sigma_per_range2) && sigma_per_range2 >= 0, "sigma_per_range2", ">= 0", sigma_per_range2);
  MlsConfig config;
  config.resolution_m = resolution;
  config.gap_m = gap;
  config.vertical_m = vertical;
  config.gate_sigmas = gate_sigmas;
  config.max_range_m = max_range;
  config.robot_height_m = robot_height;
  config.sensor.sigma_at_zero_m = sigma_at_zero;
  config.sensor.sigma_per_range2 = sigma_per_range2;
  return std::make_shared<MlsState>(MlsMap(config));
}

MlsBackend mls_backend(const std::string& name) {
  if (name == "parallel") return MlsBackend::parallel;
  if (name == "serial") return MlsBackend::serial;
  throw py::value_error("backend: unknown '" + name + "'; expected 'parallel' or 'serial'");
}

void insert(MlsState& state, const py::handle& points, const py::handle& origin, const std::string& backend) {
  Scan scan;
  scan.points_world = to_points_f(points, "points");
  scan.origin_world = to_vector3f(origin, "origin");
  const MlsBackend how = mls_backend(backend);
  py::gil_scoped_release release;
  std::lock_guard lock(state.mutex);
  state.map.insert(scan, how);
}

py::array_t<float> patches(MlsState& state, double x_m, double y_m) {
  std::lock_guard lock(state.mutex);
  const auto cell_patches = state.map.patches_at(x_m, y_m);
  auto result = py::array_t<float>({static_cast<py::ssize_t>(cell_patches.size()), py::ssize_t{3}});
  auto out = result.mutable_unchecked<2>();
  for (std::size_t i = 0; i < cell_patches.size(); ++i) {
    out(i, 0) = cell_patches[i].mean_m;
    out(i, 1) = cell_patches[i].variance_m2;
    out(i, 2) = cell_patches[i].depth_m;
  }
  return result;
}

// The cells of a window: the map's non-empty cells unless corners are given.
struct CellWindow {
  CellIndex min, max;
  py::ssize_t width() const { return max.x - min.x + 1; }
  py::ssize_t height() const { return max.y - min.y + 1; }
};

std::optional<CellWindow> window_of(const MlsMap& map, const py::object& min_xy, const py::object& max_xy) {
  auto bounds = map.cell_bounds();
  auto corner = [&](const py::object& xy, const char* what) {
    const auto values = py::array_t<double, py::array::forcecast>::ensure(xy);
    if (!values || values.ndim() != 1 || values.size() != 2 || !std::isfinite(values.at(0)) || !std::isfinite(values.at(1)))
      throw py::value_error(std::string(what) + ": expected 2 finite numbers (x, y) in metres");
    return map.cell_of(values.at(0), values.at(1));
  };
  CellWindow window;
  if (min_xy.is_none() || max_xy.is_none()) {
    if (!bounds) return std::nullopt;
    window = {bounds->first, bounds->second};
  }
  if (!min_xy.is_none()) window.min = corner(min_xy, "min_xy");
  if (!max_xy.is_none()) window.max = corner(max_xy, "max_xy");
  if (window.max.x < window.min.x || window.max.y < window.min.y) throw py::value_error("max_xy lies below min_xy");
  if (window.width() * window.height() > (py::ssize_t{1} << 30))
    throw py::value_error("window of " + std::to_string(window.width()) + " x " + std::to_string(window.height()) +
                          " cells is too large");
  return window;
}

py::dict layers(MlsState& state, const py::object& min_xy, const py::object& max_xy, const py::object& robot_height,
                double step, int min_neighbours) {
  std::unique_lock lock(state.mutex);
  const MlsMap& map = state.map;
  const auto window = window_of(map, min_xy, max_xy);
  const py::ssize_t rows = window ? window->height() : 0, columns = window ? window->width() : 0;
  const std::optional<double> robot_height_m =
      robot_height.is_none() ? std::nullopt : std::optional<double>(robot_height.cast<double>());
  const TraversabilityConfig traversability{step, min_neighbours};

  auto elevation = py::array_t<float>({rows, columns});
  auto bottom = py::array_t<float>({rows, columns});
  auto extended_height = py::array_t<float>({rows, columns});
  auto extended_class = py::array_t<uint8_t>({rows, columns});
  auto patch_class = py::array_t<int8_t>({rows, columns});
  auto patch_count = py::array_t<uint16_t>({rows, columns});
  auto top_out = elevation.mutable_unchecked<2>();
  auto bottom_out = bottom.mutable_unchecked<2>();
  auto extended_height_out = extended_height.mutable_unchecked<2>();
  auto extended_class_out = extended_class.mutable_unchecked<2>();
  auto patch_class_out = patch_class.mutable_unchecked<2>();
  auto count_out = patch_count.mutable_unchecked<2>();
  {
    py::gil_scoped_release release;
    constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();
    for (py::ssize_t row = 0; row < rows; ++row) {
      for (py::ssize_t column = 0; column < columns; ++column) {
        const CellIndex cell{window->min.x + static_cast<int32_t>(column), window->min.y + static_cast<int32_t>(row)};
        const auto cell_patches = map.patches(cell);
        count_out(row, column) = static_cast<uint16_t>(std::min<std::size_t>(cell_patches.size(), 65535));
        if (cell_patches.empty()) {
          top_out(row, column) = bottom_out(row, column) = extended_height_out(row, column) = kUnknown;
          extended_class_out(row, column) = static_cast<uint8_t>(ExtendedClass::unknown);
          patch_class_out(row, column) = -1;
          continue;
        }
        top_out(row, column) = cell_patches.back().mean_m;
        bottom_out(row, column) = cell_patches.front().mean_m;
        const ExtendedCell extended = extended_cell(map, cell, robot_height_m);
        extended_height_out(row, column) = extended.height_m;
        extended_class_out(row, column) = static_cast<uint8_t>(extended.cell_class);
        patch_class_out(row, column) =
            static_cast<int8_t>(classify_patch(map, cell, cell_patches.size() - 1, traversability));
      }
    }
  }
  py::dict result;
  result["elevation"] = elevation;
  result["bottom"] = bottom;
  result["extended_height"] = extended_height;
  result["extended_class"] = extended_class;
  result["patch_class"] = patch_class;
  result["patch_count"] = patch_count;
  const double s = map.resolution_m();
  result["extent"] = window ? py::make_tuple(window->min.x * s, (window->max.x + 1) * s, window->min.y * s,
                                             (window->max.y + 1) * s)
                            : py::make_tuple(0.0, 0.0, 0.0, 0.0);
  result["cell_min"] = window ? py::make_tuple(window->min.x, window->min.y) : py::make_tuple(0, 0);
  return result;
}

}  // namespace

void bind_mls(py::module_& module) {
  module.attr("EXTENDED_CLASSES") = py::make_tuple("unknown", "seen_from_above", "vertical", "gap");
  module.attr("PATCH_CLASSES") = py::make_tuple("traversable", "non_traversable", "vertical");

  py::class_<MlsState, std::shared_ptr<MlsState>>(module, "MlsMap", R"(A multi-level surface map (Triebel, Pfaff, Burgard 2006).

An unbounded 2D grid of `resolution`-metre cells, each holding height-sorted surface
patches (mean height, its variance, and depth: how far the occupied interval reaches
below the top, 0 for a horizontal patch). Scans update it one measurement at a time with
a Kalman filter; `layers()` gives elevation, extended elevation and class layers as 2D
arrays for a window.

Example:
    mls = octoray.MlsMap(resolution=0.2, max_range=30.0)
    for origin, points in octoray.open_scans("scans.graph"):
        mls.insert(points, origin)
    layers = mls.layers()
    plt.imshow(layers["elevation"], origin="lower", extent=layers["extent"])
)")
      .def(py::init(&make_mls), py::arg("resolution") = 0.1, py::arg("gap") = 1.0, py::arg("vertical") = 0.10,
           py::arg("gate_sigmas") = 3.0, py::arg("max_range") = -1.0, py::arg("robot_height") = 1.0,
           py::arg("sigma_at_zero") = 0.02, py::arg("sigma_per_range2") = 5e-5,
           R"(An empty map. resolution: cell edge (m). gap: heights further apart are separate
surfaces (m). vertical: an interval taller than this is a vertical patch (m).
gate_sigmas: a measurement within this many sigma updates a patch. max_range: farther
points are ignored (m; negative: unlimited). robot_height: for gap cells (m). The height
noise of a point at range r is sigma_at_zero + sigma_per_range2 * r^2 (m).)")
      .def("insert", &insert, py::arg("points"), py::arg("origin"), py::arg("backend") = "parallel",
           R"(Inserts a scan: (N, 3) float32 points (float64 converted) seen from `origin`.

backend "parallel" (cells in parallel) or "serial" give bitwise-equal maps. Raises as
Mapper.insert; a refused call leaves the map unchanged. Runs without the GIL.)")
      .def("patches", &patches, py::arg("x"), py::arg("y"),
           "Patches of the cell at (x, y) metres, lowest first: a (K, 3) float32 array of mean height (m), "
           "variance (m^2) and depth (m); (0, 3) for an unknown cell.")
      .def("layers", &layers, py::arg("min_xy") = py::none(), py::arg("max_xy") = py::none(),
           py::arg("robot_height") = py::none(), py::arg("step") = 0.10, py::arg("min_neighbours") = 5,
           R"(Layers of the cells from min_xy to max_xy ((x, y) metres, both included; by
default the map's non-empty cells), as 2D arrays indexed [row = y, column = x], row 0 the
lowest y (plot with imshow(origin="lower", extent=result["extent"]))):
  "elevation"        float32, height of the highest patch's top (NaN: unknown);
  "bottom"           float32, height of the lowest patch's top (NaN: unknown);
  "extended_height"  float32, the height a robot meets (the ground under a gap);
  "extended_class"   uint8, index into octoray.EXTENDED_CLASSES (0: unknown);
  "patch_class"      int8, the highest patch's index into octoray.PATCH_CLASSES, -1
                     unknown (traversable: >= min_neighbours of 8 neighbours hold a patch
                     within `step` metres);
  "patch_count"      uint16, patches in the cell;
  "extent"           (x_min, x_max, y_min, y_max) of the window's cell edges, metres;
  "cell_min"         (x, y) cell index of [0, 0].
robot_height defaults to the map's.)")
      .def("write", [](MlsState& state, const std::filesystem::path& path) {
             py::gil_scoped_release release;
             std::lock_guard lock(state.mutex);
             write_mls(state.map, path);
           }, py::arg("path"), "Writes the map as .mls (see `octoray mls`); raises octoray.IoError on failure.")
      .def_property_readonly("resolution", [](MlsState& state) { return state.map.resolution_m(); }, "Cell edge, m.")
      .def_property_readonly("cell_count", [](MlsState& state) {
             std::lock_guard lock(state.mutex);
             return state.map.cell_count();
           }, "Cells holding a patch.")
      .def_property_readonly("patch_count", [](MlsState& state) {
             std::lock_guard lock(state.mutex);
             return state.map.patch_count();
           }, "Patches in all cells.")
      .def_property_readonly("memory_bytes", [](MlsState& state) {
             std::lock_guard lock(state.mutex);
             return state.map.memory_bytes();
           }, "Bytes held by the grid.")
      .def("__eq__", [](MlsState& a, MlsState& b) {
             if (&a == &b) return true;
             std::scoped_lock lock(a.mutex, b.mutex);
             return a.map == b.map;
           }, "Same config and bitwise-equal patches, cell by cell.");

  module.def("read_mls", [](const std::filesystem::path& path) {
               py::gil_scoped_release release;
               return std::make_shared<MlsState>(read_mls(path));
             }, py::arg("path"), "Reads an .mls file; raises octoray.IoError naming the file and byte offset.");
  module.def("mls_from_octree", [](const TreeHandle& tree, double robot_height) {
               MlsConfig config;
               config.robot_height_m = robot_height;
               py::gil_scoped_release release;
               return std::make_shared<MlsState>(tree.read([&](const Octree& octree) { return mls_from_octree(octree, config); }));
             }, py::arg("tree"), py::arg("robot_height") = 1.0,
             "An MlsMap from an occupancy tree: each column of occupied voxels becomes patches by the batch rule.");
}

}  // namespace octoray::python
