// SPDX-License-Identifier: BSD-3-Clause
// The picture of a 2.5D map of one height a cell (height map, elevation map): one pixel a
// cell, north up, heights coloured blue to red over their 1st to 99th percentile, cells
// without a height black.
#pragma once

#include "io/png_file.hpp"
#include "mls/mls_colours.hpp"

#include <octoray/io.hpp>
#include <octoray/mls.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

namespace octoray::detail {

/// `for_each_height(visit)` calls visit(CellIndex, double height_m) for every cell that has
/// a height; `bounds` are the smallest and largest such cell, nothing for an empty map
/// (then IoError naming `path` and `map_name`).
template <class ForEachHeight>
void write_heights_png(const std::filesystem::path& path, const char* map_name,
                       const std::optional<std::pair<CellIndex, CellIndex>>& bounds,
                       const ForEachHeight& for_each_height) {
  if (!bounds) throw IoError(path.string() + ": the " + map_name + " is empty, nothing to render");
  const auto width = static_cast<std::size_t>(int64_t{bounds->second.x} - bounds->first.x + 1);
  const auto height = static_cast<std::size_t>(int64_t{bounds->second.y} - bounds->first.y + 1);
  check_png_size(path, width, height, "cells");
  std::vector<float> heights;
  for_each_height([&](CellIndex, double z_m) { heights.push_back(static_cast<float>(z_m)); });
  const auto range = colour_range(std::move(heights));
  const double low = range.first, high = range.second;
  RgbImage image(static_cast<uint32_t>(width), static_cast<uint32_t>(height), 0);
  for_each_height([&](CellIndex c, double z_m) {
    const Rgb colour = height_colour((z_m - low) / (high - low));
    uint8_t* pixel = image.at(static_cast<std::size_t>(c.x - bounds->first.x),
                              static_cast<std::size_t>(bounds->second.y - c.y));  // north up
    pixel[0] = colour.r;
    pixel[1] = colour.g;
    pixel[2] = colour.b;
  });
  write_png(image, path);
}

}  // namespace octoray::detail
