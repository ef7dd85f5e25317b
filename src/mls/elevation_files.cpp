// SPDX-License-Identifier: BSD-3-Clause
// The elevation map's outputs: its mean heights as a picture, and mean and variance as a
// numpy grid for programs that want the numbers (grid_map's "elevation" and "variance").
#include "io/npy_file.hpp"
#include "mls/height_png.hpp"

#include <octoray/elevation.hpp>
#include <octoray/io.hpp>

#include <array>
#include <cstdint>
#include <limits>
#include <new>
#include <vector>

namespace octoray {

void write_elevation_png(const ElevationMap& map, const std::filesystem::path& path) {
  detail::write_heights_png(path, "elevation map", map.cell_bounds(), [&](const auto& visit) {
    map.for_each_cell([&](CellIndex c, const ElevationCell& cell) { visit(c, cell.mean_m); });
  });
}

void write_elevation_npy(const ElevationMap& map, const std::filesystem::path& path) {
  const auto bounds = map.cell_bounds();
  if (!bounds) throw IoError(path.string() + ": the elevation map is empty, nothing to write");
  const auto nx = static_cast<std::size_t>(int64_t{bounds->second.x} - bounds->first.x + 1);
  const auto ny = static_cast<std::size_t>(int64_t{bounds->second.y} - bounds->first.y + 1);
  std::vector<float> values;
  try {
    if (nx > values.max_size() / ny / 2) throw std::bad_alloc();
    values.assign(nx * ny * 2, std::numeric_limits<float>::quiet_NaN());
  } catch (const std::bad_alloc&) {
    throw IoError(path.string() + ": a grid of " + std::to_string(nx) + " x " + std::to_string(ny) +
                  " cells does not fit in memory");
  }
  map.for_each_cell([&](CellIndex c, const ElevationCell& cell) {
    const std::size_t at = (static_cast<std::size_t>(c.x - bounds->first.x) * ny +
                            static_cast<std::size_t>(c.y - bounds->first.y)) * 2;
    values[at] = cell.mean_m;
    values[at + 1] = cell.variance_m2;
  });
  const std::array<std::size_t, 3> shape{nx, ny, 2};
  detail::write_npy_float32(path, shape, values);
}

}  // namespace octoray
