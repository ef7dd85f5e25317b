// SPDX-License-Identifier: BSD-3-Clause
// What the query tests share: the Ouster map at 0.2 m with its liboctomap copy, hostile
// rays, and castRay's answer in octoray's terms.
#pragma once

#include "support/octomap_oracle.hpp"

#include <octoray/mapper.hpp>
#include <octoray/octree.hpp>

#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace octoray::test {

inline const std::vector<Scan>& ouster_scans() {
  static const auto scans = load_graph_as_graph2tree(test_data_dir() + "/ouster-os1-128/scans.graph");
  return scans;
}

inline MapConfig ouster_config() {
  MapConfig config;
  config.resolution_m = 0.2;
  config.max_range_m = 30.0;
  return config;
}

/// The Ouster scans mapped at 0.2 m, 30 m max range.
inline const Octree& ouster_tree() {
  static const Octree tree = [] {
    Mapper mapper(ouster_config(), MapperOptions{Backend::tbb, 0, -1});
    for (const Scan& scan : ouster_scans()) mapper.insert(scan);
    return mapper.tree();
  }();
  return tree;
}

/// liboctomap's copy of ouster_tree().
inline const octomap::OcTree& ouster_octomap() {
  static const std::unique_ptr<octomap::OcTree> tree = ouster_tree().to_octomap();
  return *tree;
}

/// Rays a planner would not cast: along axes and diagonals from voxel borders and
/// centres, from unknown space, zero / NaN / infinite directions, origins outside the key
/// range, plus `toward_points` rays from the scan origins to scan points and as many
/// random ones.
inline std::vector<Ray> hostile_rays(double resolution_m, std::size_t toward_points) {
  std::vector<Ray> rays;
  const float res = static_cast<float>(resolution_m);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Eigen::Vector3f> directions = {
      {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {1, 1, 0}, {1, -1, 0},
      {1, 1, 1}, {-1, 1, -1}, {3, 1, 0}, {0.5f, 0, 1e-7f}, {1e-30f, 1, 0}};
  for (const Scan& scan : ouster_scans()) {
    const Eigen::Vector3f o = scan.origin_world;
    // The origin itself, its voxel's lower corner (on three borders) and its centre.
    const Eigen::Vector3f corner = (o / res).array().floor().matrix() * res;
    for (const Eigen::Vector3f& origin : {o, corner, Eigen::Vector3f(corner.array() + res / 2)})
      for (const auto& d : directions) rays.push_back(Ray{origin, d});
  }
  // Diagonals from voxel centres and corners near the sensor: ties between axes, where
  // the half-voxel offset's rounding decides which axis steps first.
  for (int i = -40; i <= 40; ++i) {
    const Eigen::Vector3f centre = (Eigen::Vector3f(float(i), float(-i / 2), float(i % 3)).array() + 0.5f) * res;
    const Eigen::Vector3f corner = Eigen::Vector3f(float(i), float(i % 7), 0.0f) * res;
    for (const Eigen::Vector3f d : {Eigen::Vector3f(1, 1, 0), Eigen::Vector3f(-1, 1, 1), Eigen::Vector3f(1, 0, -1)}) {
      rays.push_back(Ray{centre, d});
      rays.push_back(Ray{corner, d});
    }
  }
  // Unknown space (far above the map), a voxel border plane, and degenerate input.
  for (const auto& d : directions) {
    rays.push_back(Ray{Eigen::Vector3f(3.0f, -2.0f, 40.0f), d});
    rays.push_back(Ray{Eigen::Vector3f(2 * res, 0.0f, 0.0f), d});
  }
  for (const Eigen::Vector3f d : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(nan, 0, 0), Eigen::Vector3f(inf, 0, 0),
                                  Eigen::Vector3f(-inf, 1, 0), Eigen::Vector3f(1e30f, 1e30f, 0)})
    rays.push_back(Ray{ouster_scans()[0].origin_world, d});
  const float edge = static_cast<float>(kTreeMaxVal * resolution_m);
  rays.push_back(Ray{Eigen::Vector3f(edge + 1.0f, 0, 0), Eigen::Vector3f(-1, 0, 0)});
  rays.push_back(Ray{Eigen::Vector3f(nan, 0, 0), Eigen::Vector3f(1, 0, 0)});
  rays.push_back(Ray{Eigen::Vector3f(edge - 3.0f, 0, 0), Eigen::Vector3f(1, 0, 0)});       // walks off the edge
  rays.push_back(Ray{Eigen::Vector3f(-edge + 0.01f, 5, 5), Eigen::Vector3f(-1, 0.1f, 0)});  // the lower edge

  std::mt19937 rng(7);
  for (const Scan& scan : ouster_scans()) {
    const std::size_t stride = std::max<std::size_t>(1, scan.points_world.size() / (toward_points / 3 + 1));
    for (std::size_t i = 0; i < scan.points_world.size(); i += stride)
      rays.push_back(Ray{scan.origin_world, scan.points_world[i] - scan.origin_world});
  }
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  for (std::size_t i = 0; i < toward_points; ++i) {
    const Eigen::Vector3f origin = ouster_scans()[i % 3].origin_world + Eigen::Vector3f(unit(rng), unit(rng), unit(rng)) * 3.0f;
    rays.push_back(Ray{origin, Eigen::Vector3f(unit(rng), unit(rng), unit(rng))});
  }
  return rays;
}

inline octomap::point3d to_point3d(const Eigen::Vector3f& v) { return octomap::point3d(v.x(), v.y(), v.z()); }

/// OcTree::castRay's return value and `end` (has_end: castRay wrote it).
inline RayHit octomap_cast(const octomap::OcTree& tree, const Ray& ray, bool ignore_unknown, double max_range_m) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  octomap::point3d end(nan, nan, nan);
  RayHit hit;
  hit.hit = tree.castRay(to_point3d(ray.origin_m), to_point3d(ray.direction), end, ignore_unknown, max_range_m);
  hit.has_end = !std::isnan(end.x());
  if (hit.has_end) {
    const octomap::OcTreeKey key = tree.coordToKey(end);
    hit.end_key = Key{key[0], key[1], key[2]};
    hit.end_m = Eigen::Vector3f(end.x(), end.y(), end.z());
  }
  return hit;
}

inline bool same_hit(const RayHit& a, const RayHit& b) {
  if (a.hit != b.hit || a.has_end != b.has_end) return false;
  return !a.has_end || (a.end_key == b.end_key && a.end_m == b.end_m);
}

}  // namespace octoray::test
