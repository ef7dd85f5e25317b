// SPDX-License-Identifier: BSD-3-Clause
#include "io/png_file.hpp"
#include "mls/mls_colours.hpp"

#include <octoray/elevation.hpp>
#include <octoray/mls_io.hpp>

#include <algorithm>
#include <vector>

namespace octoray {

namespace {

std::pair<double, double> height_range(const MlsMap& map, bool top) {
  std::vector<float> heights;
  map.for_each_cell([&](CellIndex, std::span<const Patch> p) { heights.push_back(top ? p.back().mean_m : p.front().mean_m); });
  return colour_range(std::move(heights));
}

}  // namespace

std::optional<MlsLayer> parse_mls_layer(std::string_view name) {
  if (name == "top") return MlsLayer::top;
  if (name == "bottom") return MlsLayer::bottom;
  if (name == "class") return MlsLayer::classes;
  if (name == "extended") return MlsLayer::extended;
  return std::nullopt;
}

void write_mls_png(const MlsMap& map, const std::filesystem::path& path, MlsLayer layer,
                   const TraversabilityConfig& config) {
  const auto bounds = map.cell_bounds();
  if (!bounds) throw IoError(path.string() + ": the map is empty, nothing to render");
  const auto width = static_cast<std::size_t>(int64_t{bounds->second.x} - bounds->first.x + 1);
  const auto height = static_cast<std::size_t>(int64_t{bounds->second.y} - bounds->first.y + 1);
  detail::check_png_size(path, width, height, "cells");
  // Not a structured binding: clang before 16 cannot capture one in the lambda below.
  const auto range = height_range(map, layer != MlsLayer::bottom);
  const double low = range.first, high = range.second;
  detail::RgbImage image(static_cast<uint32_t>(width), static_cast<uint32_t>(height), 0);
  map.for_each_cell([&](CellIndex cell, std::span<const Patch> patches) {
    Rgb colour;
    if (layer == MlsLayer::extended) {
      colour = extended_colour(extended_cell(map, cell).cell_class);
    } else if (layer == MlsLayer::classes) {
      colour = extended_cell(map, cell).cell_class == ExtendedClass::gap
                   ? kGapColour
                   : class_colour(classify_patch(map, cell, patches.size() - 1, config));
    } else {
      const double z = layer == MlsLayer::top ? patches.back().mean_m : patches.front().mean_m;
      colour = height_colour((z - low) / (high - low));
    }
    const std::size_t row = static_cast<std::size_t>(bounds->second.y - cell.y);  // north up
    uint8_t* pixel = image.at(static_cast<std::size_t>(cell.x - bounds->first.x), row);
    pixel[0] = colour.r;
    pixel[1] = colour.g;
    pixel[2] = colour.b;
  });
  detail::write_png(image, path);
}

}  // namespace octoray
