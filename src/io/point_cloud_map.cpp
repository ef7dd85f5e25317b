// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.hpp"

#include <octoray/io.hpp>
#include <octoray/point_cloud_map.hpp>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ostream>
#include <stdexcept>
#include <unistd.h>
#include <unordered_set>
#include <vector>

namespace octoray {

namespace {

using VoxelIndex = std::array<int64_t, 3>;
struct VoxelHash {
  std::size_t operator()(const VoxelIndex& v) const {
    // Large odd multipliers spread neighbouring voxels over the buckets.
    const auto u = [&](int axis) { return static_cast<uint64_t>(v[axis]); };  // unsigned: wraps, never overflows
    return static_cast<std::size_t>(u(0) * 73856093u ^ u(1) * 19349663u ^ u(2) * 83492791u);
  }
};

}  // namespace

struct PointCloudMap::VoxelSet {
  std::unordered_set<VoxelIndex, VoxelHash> kept;
};

PointCloudMap::PointCloudMap(double voxel_m, double max_range_m)
    : voxel_m_(voxel_m), max_range_m_(max_range_m), spool_(std::tmpfile(), &std::fclose) {
  if (!(voxel_m >= 0.0) || !std::isfinite(voxel_m))
    throw std::invalid_argument("point cloud voxel filter edge must be 0 (none) or positive");
  if (!std::isfinite(max_range_m)) throw std::invalid_argument("point cloud max range must be finite");
  if (!spool_) throw IoError(std::string("cannot make a scratch file for the point cloud: ") + std::strerror(errno));
  if (voxel_m > 0.0) voxels_ = std::make_unique<VoxelSet>();
}
PointCloudMap::PointCloudMap(PointCloudMap&&) noexcept = default;
PointCloudMap& PointCloudMap::operator=(PointCloudMap&&) noexcept = default;
PointCloudMap::~PointCloudMap() = default;

void PointCloudMap::insert(const Scan& scan) {
  std::vector<float> kept;
  kept.reserve(3 * scan.points_world.size());
  const double inverse = voxel_m_ > 0.0 ? 1.0 / voxel_m_ : 0.0;
  for (const Eigen::Vector3f& point : scan.points_world) {
    if (!point.allFinite()) continue;
    const Eigen::Vector3f offset = point - scan.origin_world;
    if (max_range_m_ >= 0.0 && static_cast<float>(std::sqrt(double(offset.squaredNorm()))) > max_range_m_) continue;
    if (voxels_) {
      const VoxelIndex voxel = {static_cast<int64_t>(std::floor(point.x() * inverse)),
                                static_cast<int64_t>(std::floor(point.y() * inverse)),
                                static_cast<int64_t>(std::floor(point.z() * inverse))};
      if (!voxels_->kept.insert(voxel).second) continue;
    }
    kept.insert(kept.end(), {point.x(), point.y(), point.z()});
  }
  if (std::fwrite(kept.data(), sizeof(float), kept.size(), spool_.get()) != kept.size())
    throw IoError(std::string("point cloud scratch file: write failed: ") + std::strerror(errno));
  point_count_ += kept.size() / 3;
}

void PointCloudMap::write_ply(const std::filesystem::path& path) const {
  if (std::fflush(spool_.get()) != 0) throw IoError(path.string() + ": scratch file: " + std::strerror(errno));
  detail::write_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment octoray point cloud map";
    if (voxel_m_ > 0.0) out << ", first point of each " << voxel_m_ << " m voxel";
    out << "\nelement vertex " << point_count_ << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    std::vector<char> buffer(1 << 20);
    std::size_t left = spool_bytes();
    for (long offset = 0; left > 0;) {
      const std::size_t chunk = std::min(left, buffer.size());
      if (::pread(fileno(spool_.get()), buffer.data(), chunk, offset) != static_cast<ssize_t>(chunk))
        throw IoError(path.string() + ": cannot read back the point cloud's scratch file");
      out.write(buffer.data(), static_cast<std::streamsize>(chunk));
      left -= chunk;
      offset += static_cast<long>(chunk);
    }
  });
}

std::size_t PointCloudMap::memory_bytes() const {
  if (!voxels_) return 0;
  // A node of the set: the key, the cached hash and the next pointer; one pointer a bucket.
  return voxels_->kept.bucket_count() * sizeof(void*) +
         voxels_->kept.size() * (sizeof(VoxelIndex) + sizeof(std::size_t) + sizeof(void*));
}

}  // namespace octoray
