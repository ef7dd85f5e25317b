// SPDX-License-Identifier: BSD-3-Clause
#include "core/discretize.hpp"

#include <octoray/key.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

namespace octoray::detail {

namespace {

/// OcTreeBaseImpl::coordToKey(double): `(int)floor(factor * c) + tree_max_val`, stored as
/// a 16-bit key; the out-of-range int conversion made explicit as x86-64's cvttsd2si.
uint16_t unchecked_key(float coordinate, double inverse_resolution) {
  const double floored = std::floor(inverse_resolution * coordinate);
  const int32_t as_int = (floored >= static_cast<double>(INT32_MIN) && floored < 2147483648.0)
                             ? static_cast<int32_t>(floored)
                             : INT32_MIN;
  return static_cast<uint16_t>(static_cast<uint32_t>(as_int) + static_cast<uint32_t>(kTreeMaxVal));
}

}  // namespace

void discretize_points(std::span<const Eigen::Vector3f> points, double resolution_m,
                       std::vector<Eigen::Vector3f>& out) {
  const double inverse_resolution = 1.0 / resolution_m;
  std::vector<uint64_t> codes;
  codes.reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    codes.push_back(morton_code(Key{unchecked_key(p.x(), inverse_resolution), unchecked_key(p.y(), inverse_resolution),
                                    unchecked_key(p.z(), inverse_resolution)}));
  // computeUpdate's result does not depend on the order of its points: sorted is as good.
  std::sort(codes.begin(), codes.end());
  codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
  out.clear();
  out.reserve(codes.size());
  for (uint64_t code : codes) {
    const Key key = key_from_morton(code);
    out.emplace_back(static_cast<float>(key_to_coord(key.x, resolution_m)),
                     static_cast<float>(key_to_coord(key.y, resolution_m)),
                     static_cast<float>(key_to_coord(key.z, resolution_m)));
  }
}

}  // namespace octoray::detail
