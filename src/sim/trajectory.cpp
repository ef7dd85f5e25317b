// SPDX-License-Identifier: BSD-3-Clause
#include "sim/trajectory.hpp"

#include "io/input_file.hpp"
#include "io/text_numbers.hpp"

#include <octoray/io.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <string>

namespace octoray::detail {

namespace {

struct Grid {
  int nx = 0, ny = 0;
  std::vector<char> free;  // row-major, x fastest
  int index(int x, int y) const { return y * nx + x; }
};

constexpr int kStep[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};

/// Breadth-first distances (in cells) from `start` over free cells; -1 where unreachable.
/// `parent` receives each reached cell's predecessor. Neighbours are visited in a fixed
/// order, so ties between equally far cells always resolve the same way.
std::vector<int> distances_from(const Grid& grid, int start, std::vector<int>* parent = nullptr) {
  std::vector<int> distance(grid.free.size(), -1);
  if (parent) parent->assign(grid.free.size(), -1);
  std::deque<int> queue{start};
  distance[start] = 0;
  while (!queue.empty()) {
    const int cell = queue.front();
    queue.pop_front();
    const int x = cell % grid.nx, y = cell / grid.nx;
    for (const auto& step : kStep) {
      const int nx = x + step[0], ny = y + step[1];
      if (nx < 0 || ny < 0 || nx >= grid.nx || ny >= grid.ny) continue;
      const int next = grid.index(nx, ny);
      if (!grid.free[next] || distance[next] >= 0) continue;
      distance[next] = distance[cell] + 1;
      if (parent) (*parent)[next] = cell;
      queue.push_back(next);
    }
  }
  return distance;
}

/// A cell of the largest 4-connected free region (the first such cell in grid order).
int cell_in_largest_region(const Grid& grid) {
  std::vector<char> seen(grid.free.size(), 0);
  int best_cell = -1;
  std::size_t best_size = 0;
  for (int cell = 0; cell < static_cast<int>(grid.free.size()); ++cell) {
    if (!grid.free[cell] || seen[cell]) continue;
    const std::vector<int> distance = distances_from(grid, cell);
    std::size_t size = 0;
    for (std::size_t i = 0; i < distance.size(); ++i)
      if (distance[i] >= 0) seen[i] = 1, ++size;
    if (size > best_size) best_size = size, best_cell = cell;
  }
  return best_cell;
}

int farthest(const std::vector<int>& distance) {
  return static_cast<int>(std::max_element(distance.begin(), distance.end()) - distance.begin());
}

}  // namespace

std::vector<SensorPose> plan_free_path(const std::function<bool(const Eigen::Vector3d&)>& is_free,
                                       const Bounds& bounds, const TrajectoryOptions& options) {
  const double z = bounds.min_m.z() + options.sensor_height_m;
  const double step = options.grid_step_m;
  Grid grid;
  grid.nx = std::max(1, static_cast<int>(std::floor((bounds.max_m.x() - bounds.min_m.x()) / step)));
  grid.ny = std::max(1, static_cast<int>(std::floor((bounds.max_m.y() - bounds.min_m.y()) / step)));
  auto centre = [&](int cell) {
    return Eigen::Vector3d(bounds.min_m.x() + (cell % grid.nx + 0.5) * step,
                           bounds.min_m.y() + (cell / grid.nx + 0.5) * step, z);
  };
  grid.free.resize(static_cast<std::size_t>(grid.nx) * grid.ny);
  for (int cell = 0; cell < static_cast<int>(grid.free.size()); ++cell) grid.free[cell] = is_free(centre(cell));

  const int start = cell_in_largest_region(grid);
  if (start < 0)
    throw std::runtime_error("no free space at sensor height " + std::to_string(z) +
                             " m (try another --height-m or give --trajectory)");
  const int end_a = farthest(distances_from(grid, start));
  std::vector<int> parent;
  const int end_b = farthest(distances_from(grid, end_a, &parent));
  std::vector<Eigen::Vector3d> path;
  for (int cell = end_b; cell >= 0; cell = parent[cell]) path.push_back(centre(cell));

  std::vector<SensorPose> poses(options.scans);
  const double last = static_cast<double>(path.size() - 1);
  for (int k = 0; k < options.scans; ++k) {
    const double along = options.scans == 1 ? 0.0 : last * k / (options.scans - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(along), path.size() - 1);
    const std::size_t j = std::min(i + 1, path.size() - 1);
    const double t = along - static_cast<double>(i);
    SensorPose& pose = poses[k];
    pose.position_m = (1.0 - t) * path[i] + t * path[j];
    if (!is_free(pose.position_m)) pose.position_m = t < 0.5 ? path[i] : path[j];
    // Face along the path; at its last cell, along the step that led there.
    Eigen::Vector3d heading = Eigen::Vector3d::UnitX();
    if (j != i) heading = path[j] - path[i];
    else if (i > 0) heading = path[i] - path[i - 1];
    pose.yaw_rad = std::atan2(heading.y(), heading.x());
  }
  return poses;
}

}  // namespace octoray::detail

namespace octoray {

std::vector<SensorPose> read_trajectory(const std::filesystem::path& path) {
  std::ifstream in = detail::open_input_file(path);
  std::vector<SensorPose> poses;
  std::vector<std::string_view> fields;
  std::string line;
  for (std::size_t line_number = 1; std::getline(in, line); ++line_number) {
    const std::string_view text = std::string_view(line).substr(0, line.find('#'));
    detail::split_fields(text, fields);
    if (fields.empty()) continue;
    const std::string place = detail::text_place(path.string(), line_number);
    if (fields.size() != 6)
      throw IoError(place + "expected 6 numbers 'x y z roll pitch yaw', got " + std::to_string(fields.size()));
    double values[6];
    for (int i = 0; i < 6; ++i) {
      const auto value = detail::parse_double(fields[i]);
      if (!value || !std::isfinite(*value))
        throw IoError(place + detail::quote_token(fields[i]) + " is not a finite number");
      values[i] = *value;
    }
    poses.push_back(SensorPose{Eigen::Vector3d(values[0], values[1], values[2]), values[3], values[4], values[5]});
  }
  if (in.bad()) throw IoError(path.string() + ": read error");
  if (poses.empty()) throw IoError(path.string() + ": no poses");
  return poses;
}

}  // namespace octoray
