// SPDX-License-Identifier: BSD-3-Clause
// What the Python tests compare the module with: octoray's C++ API and liboctomap on a
// tree file, for points read from a raw float64 file.
//   tree_oracle search TREE POINTS OUT   per point: f32 log-odds (NaN unknown), u8 known
//   tree_oracle cast TREE RAYS IGNORE_UNKNOWN MAX_RANGE OUT   RAYS: f64 origin xyz, direction
//       xyz a ray; Octree::cast_ray per ray: u8 hit, u8 has_end, f32 end x y z (NaN no end)
//   tree_oracle leaves TREE MIN_X MIN_Y MIN_Z MAX_X MAX_Y MAX_Z DEPTH OUT
//       liboctomap's begin_leafs_bbx: per leaf f64 x y z, f64 size, f32 log-odds, u8 depth
#include <octoray/io.hpp>
#include <octoray/ray_cast.hpp>
#include <octomap/OcTree.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace {

std::vector<double> read_doubles(const char* path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<double> values;
  double value = 0.0;
  while (in.read(reinterpret_cast<char*>(&value), sizeof value)) values.push_back(value);
  return values;
}

template <typename T>
void put(std::ofstream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

octoray::Octree load(const char* path) {
  return octoray::read_tree(path, octoray::to_log_odds(octoray::MapConfig{}));
}

int search(const char* tree_path, const char* points_path, const char* out_path) {
  const octoray::Octree tree = load(tree_path);
  const std::vector<double> points = read_doubles(points_path);
  std::ofstream out(out_path, std::ios::binary);
  for (std::size_t i = 0; i + 2 < points.size(); i += 3) {
    const auto hit = tree.search(Eigen::Vector3d(points[i], points[i + 1], points[i + 2]));
    put(out, hit ? hit->log_odds : std::numeric_limits<float>::quiet_NaN());
    put(out, static_cast<uint8_t>(hit.has_value()));
  }
  return out ? 0 : 1;
}

int cast(char** argv) {
  const octoray::Octree tree = load(argv[2]);
  const std::vector<double> rays = read_doubles(argv[3]);
  const bool ignore_unknown = std::stoi(argv[4]) != 0;
  const double max_range_m = std::stod(argv[5]);
  std::ofstream out(argv[6], std::ios::binary);
  for (std::size_t i = 0; i + 5 < rays.size(); i += 6) {
    const Eigen::Vector3f origin(static_cast<float>(rays[i]), static_cast<float>(rays[i + 1]), static_cast<float>(rays[i + 2]));
    const Eigen::Vector3f direction(static_cast<float>(rays[i + 3]), static_cast<float>(rays[i + 4]),
                                    static_cast<float>(rays[i + 5]));
    const octoray::RayHit hit = tree.cast_ray(origin, direction, ignore_unknown, max_range_m);
    put(out, static_cast<uint8_t>(hit.hit));
    put(out, static_cast<uint8_t>(hit.has_end));
    for (int axis = 0; axis < 3; ++axis) put(out, hit.has_end ? hit.end_m[axis] : std::numeric_limits<float>::quiet_NaN());
  }
  return out ? 0 : 1;
}

int leaves(char** argv) {
  const auto tree = load(argv[2]).to_octomap();
  const octomap::point3d min(std::stof(argv[3]), std::stof(argv[4]), std::stof(argv[5]));
  const octomap::point3d max(std::stof(argv[6]), std::stof(argv[7]), std::stof(argv[8]));
  std::ofstream out(argv[10], std::ios::binary);
  for (auto it = tree->begin_leafs_bbx(min, max, std::stoi(argv[9])), end = tree->end_leafs_bbx(); it != end; ++it) {
    put(out, it.getX() * 1.0);
    put(out, it.getY() * 1.0);
    put(out, it.getZ() * 1.0);
    put(out, it.getSize());
    put(out, it->getLogOdds());
    put(out, static_cast<uint8_t>(it.getDepth()));
  }
  return out ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "search" && argc == 5) return search(argv[2], argv[3], argv[4]);
  if (mode == "cast" && argc == 7) return cast(argv);
  if (mode == "leaves" && argc == 11) return leaves(argv);
  std::cerr << "usage: tree_oracle search TREE POINTS OUT | cast TREE RAYS IGNORE_UNKNOWN MAX_RANGE OUT | leaves TREE MIN_XYZ MAX_XYZ DEPTH OUT\n";
  return 2;
}
