// SPDX-License-Identifier: BSD-3-Clause
// numpy's .npy format, version 1.0, for the dense arrays octoray writes (the voxel grid,
// the elevation map): little-endian float32 in C order.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

namespace octoray::detail {

/// Writes `values` as an array of `shape` (C order: the last index varies fastest) through
/// a temporary (write_atomically). The caller makes values.size() the product of shape.
void write_npy_float32(const std::filesystem::path& path, std::span<const std::size_t> shape,
                       std::span<const float> values);

}  // namespace octoray::detail
