// SPDX-License-Identifier: BSD-3-Clause
// RGB images as PNG, shared by every render (MLS layers, octree slices and top views).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace octoray::detail {

/// Largest image a render writes (3 bytes a pixel in memory, 768 MiB at this size).
inline constexpr std::size_t kMaxPngPixels = std::size_t{1} << 28;

/// An RGB image, rows top to bottom, 3 bytes a pixel.
struct RgbImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> pixels;
  RgbImage(uint32_t width_px, uint32_t height_px, uint8_t fill)
      : width(width_px), height(height_px), pixels(std::size_t{width_px} * height_px * 3, fill) {}
  uint8_t* at(std::size_t column, std::size_t row) { return &pixels[(row * width + column) * 3]; }
};

/// Throws IoError naming `path` when `width` x `height` `what` is more than kMaxPngPixels.
void check_png_size(const std::filesystem::path& path, std::size_t width, std::size_t height, const std::string& what);

/// Encodes `image` and writes it to `path` through a temporary (write_atomically).
void write_png(const RgbImage& image, const std::filesystem::path& path);

}  // namespace octoray::detail
