// SPDX-License-Identifier: BSD-3-Clause
#include "core/backend_table.hpp"
#include "core/discretize.hpp"
#include "core/occupancy_update.hpp"

#include <octoray/voxel_grid.hpp>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace octoray {

namespace {

std::string gigabytes(std::size_t bytes) {
  std::ostringstream text;
  text.precision(3);
  text << double(bytes) / 1e9 << " GB";
  return text.str();
}

/// Checked before the grid's memory is taken.
const MapConfig& validated(const MapConfig& config) {
  validate(config);
  return config;
}

}  // namespace

std::size_t VoxelGrid::default_max_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page_bytes = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_bytes <= 0) return std::size_t{1} << 32;  // unknown: 4 GiB
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page_bytes) / 2;
}

std::size_t VoxelGrid::bytes_for(const KeyBox& box) {
  std::size_t voxels = 1;
  for (int axis = 0; axis < 3; ++axis) voxels *= std::size_t(box.max[axis]) - box.min[axis] + 1;  // < 2^48
  return voxels * sizeof(float);
}

VoxelGrid::VoxelGrid(double resolution_m, const LogOddsParams& params, const KeyBox& box, std::size_t max_bytes)
    : resolution_m_(resolution_m), params_(params), box_(box) {
  for (int axis = 0; axis < 3; ++axis) {
    if (box.min[axis] > box.max[axis])
      throw std::invalid_argument("grid bounds: min above max on axis " + std::string(1, "xyz"[axis]));
    shape_[axis] = std::size_t(box.max[axis]) - box.min[axis] + 1;
  }
  const std::size_t bytes = bytes_for(box);
  if (bytes > max_bytes) {
    std::ostringstream text;
    text << "a grid of " << shape_[0] << " x " << shape_[1] << " x " << shape_[2] << " voxels of " << resolution_m
         << " m needs " << gigabytes(bytes) << ", more than the " << gigabytes(max_bytes)
         << " allowed (half this machine's memory by default): use a coarser resolution or smaller bounds";
    throw std::length_error(text.str());
  }
  values_.assign(bytes / sizeof(float), std::numeric_limits<float>::quiet_NaN());
}

bool VoxelGrid::contains(const Key& key) const {
  for (int axis = 0; axis < 3; ++axis)
    if (key[axis] < box_.min[axis] || key[axis] > box_.max[axis]) return false;
  return true;
}

std::size_t VoxelGrid::index(const Key& key) const {
  return ((std::size_t(key.x - box_.min.x) * shape_[1]) + std::size_t(key.y - box_.min.y)) * shape_[2] +
         std::size_t(key.z - box_.min.z);
}

std::optional<float> VoxelGrid::log_odds(const Key& key) const {
  if (!contains(key)) return std::nullopt;
  const float value = values_[index(key)];
  if (std::isnan(value)) return std::nullopt;
  return value;
}

void VoxelGrid::update(const Key& key, bool occupied) {
  float& value = values_[index(key)];
  const float delta = occupied ? params_.hit : params_.miss;
  if (std::isnan(value)) {
    value = detail::add_clamped(0.0f, delta, params_);  // a new node starts at 0
    return;
  }
  if (detail::at_bound(value, delta, params_)) return;
  value = detail::add_clamped(value, delta, params_);
}

struct VoxelGridMapper::Impl {
  std::unique_ptr<detail::UpdateStage> stage;
  detail::ScanUpdates updates;
  Scan discretized;
};

VoxelGridMapper::VoxelGridMapper(const MapConfig& config, const KeyBox& box, const MapperOptions& options,
                                 std::size_t max_bytes)
    : config_(config), grid_(validated(config).resolution_m, to_log_odds(config), box, max_bytes),
      impl_(std::make_unique<Impl>()) {
  validate(options);
  if (config.bbx) throw InvalidConfig("bbx", "a voxel grid takes its bounds instead of a bounding-box limit");
  const Backend backend = resolve_backend(options.backend);
  impl_->stage = detail::make_update_stage(
      backend, detail::make_traversal_params(config.resolution_m, config.max_range_m), options.threads,
      options.device_index);
}

VoxelGridMapper::~VoxelGridMapper() = default;

void VoxelGridMapper::insert(const Scan& scan) {
  if (config_.discretize) {
    impl_->discretized.origin_world = scan.origin_world;
    detail::discretize_points(scan.points_world, config_.resolution_m, impl_->discretized.points_world);
  }
  impl_->stage->compute(config_.discretize ? impl_->discretized : scan, impl_->updates);
  // Sorted by Morton code, misses and hits of one key are already merged (occupied wins).
  for (const detail::VoxelUpdate update : impl_->updates.updates) {
    const Key key = key_from_morton(update >> 1);
    if (grid_.contains(key)) grid_.update(key, (update & 1) != 0);
  }
}

void KeyBoxBuilder::add(const Eigen::Vector3f& point) {
  std::array<std::optional<uint16_t>, 3> keys;
  for (int axis = 0; axis < 3; ++axis) {
    keys[axis] = coord_to_key(point[axis], inverse_resolution_);
    if (!keys[axis]) return;  // its rays are dropped, as OctoMap drops them
  }
  const Key key{*keys[0], *keys[1], *keys[2]};
  if (!box_) box_ = KeyBox{key, key};
  box_->min = Key{std::min(box_->min.x, key.x), std::min(box_->min.y, key.y), std::min(box_->min.z, key.z)};
  box_->max = Key{std::max(box_->max.x, key.x), std::max(box_->max.y, key.y), std::max(box_->max.z, key.z)};
}

void KeyBoxBuilder::add(const Scan& scan) {
  if (!scan.origin_world.allFinite()) return;  // nothing of the scan is traced
  add(scan.origin_world);
  for (const Eigen::Vector3f& point : scan.points_world) {
    if (!point.allFinite()) continue;
    const Eigen::Vector3f offset = point - scan.origin_world;
    const double range_m = std::sqrt(double(offset.squaredNorm()));
    if (max_range_m_ >= 0.0 && range_m > max_range_m_)
      add(Eigen::Vector3f(scan.origin_world + offset * static_cast<float>(max_range_m_ / range_m)));
    else
      add(point);
  }
}

std::optional<KeyBox> KeyBoxBuilder::box() const {
  if (!box_) return std::nullopt;
  KeyBox grown = *box_;
  grown.min = Key{uint16_t(std::max(grown.min.x - 1, 0)), uint16_t(std::max(grown.min.y - 1, 0)),
                  uint16_t(std::max(grown.min.z - 1, 0))};
  grown.max = Key{uint16_t(std::min(grown.max.x + 1, 65535)), uint16_t(std::min(grown.max.y + 1, 65535)),
                  uint16_t(std::min(grown.max.z + 1, 65535))};
  return grown;
}

}  // namespace octoray
