// SPDX-License-Identifier: BSD-3-Clause
#include "arrays.hpp"
#include "bindings.hpp"

#include <octoray/elevation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

namespace octoray::python {
namespace {

// An ElevationMap, the MLS settings that turn scans into measurements, the extent of the
// cells measured so far (the map itself keeps no bounds) and the lock of its GIL-free calls.
struct ElevationState {
  ElevationState(double resolution_m, const MlsConfig& config_in) : map(resolution_m), config(config_in) {}
  ElevationMap map;
  MlsConfig config;
  double min_x_m = std::numeric_limits<double>::infinity(), min_y_m = min_x_m;
  double max_x_m = -min_x_m, max_y_m = -min_x_m;
  std::mutex mutex;
};

std::shared_ptr<ElevationState> make_elevation(double resolution, double max_range, double sigma_at_zero,
                                               double sigma_per_range2) {
  if (!(std::isfinite(resolution) && resolution > 0)) throw py::value_error("resolution: must be > 0");
  if (!std::isfinite(max_range)) throw py::value_error("max_range: must be finite (negative: unlimited)");
  if (!(sigma_at_zero >= 0 && sigma_per_range2 >= 0 && std::isfinite(sigma_at_zero + sigma_per_range2)))
    throw py::value_error("sigma_at_zero, sigma_per_range2: must be finite and >= 0");
  MlsConfig config;
  config.resolution_m = resolution;
  config.max_range_m = max_range;
  config.sensor.sigma_at_zero_m = sigma_at_zero;
  config.sensor.sigma_per_range2 = sigma_per_range2;
  return std::make_shared<ElevationState>(resolution, config);
}

void insert(ElevationState& state, const py::handle& points, const py::handle& origin) {
  Scan scan;
  scan.points_world = to_points_f(points, "points");
  scan.origin_world = to_vector3f(origin, "origin");
  py::gil_scoped_release release;
  std::lock_guard lock(state.mutex);
  const std::vector<Measurement> measurements = to_measurements(scan, state.config);
  state.map.insert(measurements);
  for (const Measurement& m : measurements) {
    state.min_x_m = std::min<double>(state.min_x_m, m.x_m);
    state.max_x_m = std::max<double>(state.max_x_m, m.x_m);
    state.min_y_m = std::min<double>(state.min_y_m, m.y_m);
    state.max_y_m = std::max<double>(state.max_y_m, m.y_m);
  }
}

py::dict layers(ElevationState& state, const py::object& min_xy, const py::object& max_xy) {
  std::unique_lock lock(state.mutex);
  const double s = state.map.resolution_m();
  auto corner = [&](const py::object& xy, double x_m, double y_m, const char* what) {
    if (xy.is_none()) return std::pair{std::floor(x_m / s), std::floor(y_m / s)};
    const auto values = py::array_t<double, py::array::forcecast>::ensure(xy);
    if (!values || values.ndim() != 1 || values.size() != 2 || !std::isfinite(values.at(0)) || !std::isfinite(values.at(1)))
      throw py::value_error(std::string(what) + ": expected 2 finite numbers (x, y) in metres");
    return std::pair{std::floor(values.at(0) / s), std::floor(values.at(1) / s)};
  };
  const bool empty = !(state.min_x_m <= state.max_x_m);
  if (empty && (min_xy.is_none() || max_xy.is_none())) {
    py::dict none;
    none["elevation"] = py::array_t<float>(std::vector<py::ssize_t>{0, 0});
    none["variance"] = py::array_t<float>(std::vector<py::ssize_t>{0, 0});
    none["extent"] = py::make_tuple(0.0, 0.0, 0.0, 0.0);
    return none;
  }
  const auto [x0, y0] = corner(min_xy, state.min_x_m, state.min_y_m, "min_xy");
  const auto [x1, y1] = corner(max_xy, state.max_x_m, state.max_y_m, "max_xy");
  if (x1 < x0 || y1 < y0) throw py::value_error("max_xy lies below min_xy");
  const double cells = (x1 - x0 + 1) * (y1 - y0 + 1);
  if (cells > double(1 << 30)) throw py::value_error("window of " + std::to_string(cells) + " cells is too large");
  const auto columns = static_cast<py::ssize_t>(x1 - x0 + 1), rows = static_cast<py::ssize_t>(y1 - y0 + 1);
  auto elevation = py::array_t<float>({rows, columns});
  auto variance = py::array_t<float>({rows, columns});
  auto elevation_out = elevation.mutable_unchecked<2>();
  auto variance_out = variance.mutable_unchecked<2>();
  {
    py::gil_scoped_release release;
    for (py::ssize_t row = 0; row < rows; ++row)
      for (py::ssize_t column = 0; column < columns; ++column) {
        const auto cell = state.map.cell(CellIndex{static_cast<int32_t>(x0 + column), static_cast<int32_t>(y0 + row)});
        elevation_out(row, column) = cell ? cell->mean_m : std::numeric_limits<float>::quiet_NaN();
        variance_out(row, column) = cell ? cell->variance_m2 : std::numeric_limits<float>::quiet_NaN();
      }
  }
  py::dict result;
  result["elevation"] = elevation;
  result["variance"] = variance;
  result["extent"] = py::make_tuple(x0 * s, (x1 + 1) * s, y0 * s, (y1 + 1) * s);
  return result;
}

}  // namespace

void bind_elevation(py::module_& module) {
  py::class_<ElevationState, std::shared_ptr<ElevationState>>(module, "ElevationMap", R"(A classic elevation map: one Kalman-filtered height per cell.

Fed the same measurements as an MlsMap (each point's height variance grows with its range:
sigma = sigma_at_zero + sigma_per_range2 * r^2), it keeps a single surface per cell, so
overhangs blur into it; MlsMap keeps them apart.)")
      .def(py::init(&make_elevation), py::arg("resolution") = 0.1, py::arg("max_range") = -1.0,
           py::arg("sigma_at_zero") = 0.02, py::arg("sigma_per_range2") = 5e-5,
           "An empty map of `resolution`-metre cells; points farther than max_range (m; negative: unlimited) are ignored.")
      .def("insert", &insert, py::arg("points"), py::arg("origin"),
           "Inserts a scan: (N, 3) float32 points (float64 converted) seen from `origin`; raises as Mapper.insert, "
           "a refused call leaves the map unchanged. Runs without the GIL.")
      .def("layers", &layers, py::arg("min_xy") = py::none(), py::arg("max_xy") = py::none(),
           R"(The cells from min_xy to max_xy ((x, y) metres, both included; by default every
cell measured so far) as 2D arrays indexed [row = y, column = x], row 0 the lowest y:
"elevation" (float32 height, NaN unknown), "variance" (float32, m^2, NaN unknown), and
"extent" (x_min, x_max, y_min, y_max) of the window's cell edges, for
imshow(origin="lower", extent=...).)")
      .def_property_readonly("resolution", [](ElevationState& state) { return state.map.resolution_m(); }, "Cell edge, m.")
      .def_property_readonly("cell_count", [](ElevationState& state) {
             std::lock_guard lock(state.mutex);
             return state.map.cell_count();
           }, "Cells holding a height.");
}

}  // namespace octoray::python
