// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstdint>
#include <optional>

namespace octoray {

inline constexpr int kTreeDepth = 16;
inline constexpr int kTreeMaxVal = 32768;

/// @brief A voxel address at the finest level, as octomap::OcTreeKey.
struct Key {
  uint16_t x = 0, y = 0, z = 0;
  friend bool operator==(const Key&, const Key&) = default;
  uint16_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
};

/// @brief Key of one coordinate, or nothing when outside [0, 65535] (or NaN).
/// `inverse_resolution` must be 1.0 / resolution_m (OctoMap multiplies by it).
inline std::optional<uint16_t> coord_to_key(double coordinate_m, double inverse_resolution) {
  const double scaled = inverse_resolution * coordinate_m;
  // Compare in double before any int cast: casting NaN or huge values to int is undefined.
  if (!(scaled >= -kTreeMaxVal && scaled < kTreeMaxVal)) return std::nullopt;
  // floor() by truncation, one less for a negative fraction: exact in this range, and
  // without SSE4.1's roundsd the compiler's floor takes three times the instructions.
  const int truncated = static_cast<int>(scaled);
  const int key = truncated - (scaled < truncated) + kTreeMaxVal;
  return static_cast<uint16_t>(key);
}

/// @brief Centre coordinate of a finest-level key, as OcTree::keyToCoord.
inline double key_to_coord(uint16_t key, double resolution_m) {
  return (static_cast<double>(static_cast<int>(key) - kTreeMaxVal) + 0.5) * resolution_m;
}

/// @brief Interleaves the key bits so that sorting by the code visits voxels in the
/// octree's pre-order (child index z<<2 | y<<1 | x at each depth, root first).
inline uint64_t morton_code(const Key& key) {
  auto spread = [](uint64_t v) {
    v &= 0xFFFF;
    v = (v | (v << 16)) & 0x0000FF0000FFull;
    v = (v | (v << 8)) & 0x00F00F00F00Full;
    v = (v | (v << 4)) & 0x0C30C30C30C3ull;
    v = (v | (v << 2)) & 0x249249249249ull;
    return v;
  };
  return spread(key.x) | (spread(key.y) << 1) | (spread(key.z) << 2);
}

/// @brief Inverse of morton_code.
inline Key key_from_morton(uint64_t code) {
  auto compact = [](uint64_t v) {
    v &= 0x249249249249ull;
    v = (v | (v >> 2)) & 0x0C30C30C30C3ull;
    v = (v | (v >> 4)) & 0x00F00F00F00Full;
    v = (v | (v >> 8)) & 0x0000FF0000FFull;
    v = (v | (v >> 16)) & 0xFFFF;
    return static_cast<uint16_t>(v);
  };
  return Key{compact(code), compact(code >> 1), compact(code >> 2)};
}

}  // namespace octoray
