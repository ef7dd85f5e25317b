// SPDX-License-Identifier: BSD-3-Clause
// OctoMap's bounding-box limit (setBBXMin/Max + useBBXLimit) as computeUpdate reads it:
// end points are compared with the float corners, ray keys with the corners' keys.
#pragma once

#include <octoray/key.hpp>

#include <Eigen/Core>

namespace octoray::detail {

struct BoundingBoxLimit {
  Eigen::Vector3f min_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f max_m = Eigen::Vector3f::Zero();
  Key min_key;
  Key max_key;

  /// OccupancyOcTreeBase::inBBX(point3d).
  bool contains(const Eigen::Vector3f& p) const {
    return p.x() >= min_m.x() && p.y() >= min_m.y() && p.z() >= min_m.z() && p.x() <= max_m.x() &&
           p.y() <= max_m.y() && p.z() <= max_m.z();
  }
  /// OccupancyOcTreeBase::inBBX(OcTreeKey).
  bool contains(const Key& k) const {
    return k.x >= min_key.x && k.y >= min_key.y && k.z >= min_key.z && k.x <= max_key.x && k.y <= max_key.y &&
           k.z <= max_key.z;
  }
};

}  // namespace octoray::detail
