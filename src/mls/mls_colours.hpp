// SPDX-License-Identifier: BSD-3-Clause
// Colours shared by the PLY export and the PNG renders.
#pragma once

#include <octoray/elevation.hpp>
#include <octoray/traversability.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace octoray {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

inline Rgb class_colour(PatchClass patch_class) {
  switch (patch_class) {
    case PatchClass::traversable: return {40, 180, 60};
    case PatchClass::non_traversable: return {210, 40, 40};
    case PatchClass::vertical: return {50, 90, 220};
  }
  return {};
}
inline constexpr Rgb kGapColour{240, 210, 40};

/// Extended elevation classes: vertical as the vertical patch class, gap as gap cells.
inline Rgb extended_colour(ExtendedClass extended_class) {
  switch (extended_class) {
    case ExtendedClass::seen_from_above: return {170, 170, 170};
    case ExtendedClass::vertical: return class_colour(PatchClass::vertical);
    case ExtendedClass::gap: return kGapColour;
    case ExtendedClass::unknown: break;
  }
  return {};
}

/// Height colour map from blue (low) through green and yellow to red (high), t in [0, 1].
inline Rgb height_colour(double t) {
  static constexpr std::array<Rgb, 5> kStops = {
      {{48, 18, 160}, {30, 150, 230}, {60, 200, 90}, {240, 210, 40}, {200, 30, 20}}};
  t = std::clamp(t, 0.0, 1.0) * (kStops.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), kStops.size() - 2);
  const double f = t - static_cast<double>(i);
  auto mix = [f](uint8_t a, uint8_t b) { return static_cast<uint8_t>(a + f * (b - a) + 0.5); };
  return {mix(kStops[i].r, kStops[i + 1].r), mix(kStops[i].g, kStops[i + 1].g), mix(kStops[i].b, kStops[i + 1].b)};
}

/// Height range for height_colour over the 1st to 99th percentile of `heights`, so that a
/// few stray points do not flatten the colours of everything else.
inline std::pair<double, double> colour_range(std::vector<float> heights) {
  if (heights.empty()) return {0.0, 1.0};
  const auto at = [&](double q) {
    auto it = heights.begin() + static_cast<std::ptrdiff_t>(q * double(heights.size() - 1));
    std::nth_element(heights.begin(), it, heights.end());
    return double(*it);
  };
  const double low = at(0.01), high = at(0.99);
  return {low, std::max(high, low + 1e-3)};
}

}  // namespace octoray
