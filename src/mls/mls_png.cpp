// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.hpp"
#include "mls/mls_colours.hpp"

#include <octoray/elevation.hpp>
#include <octoray/mls_io.hpp>

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <ostream>
#include <vector>

namespace octoray {

namespace {

constexpr std::size_t kMaxPixels = std::size_t{1} << 28;

void write_to_stream(png_structp png, png_bytep data, png_size_t length) {
  // A failed stream is reported by write_atomically once the image is complete.
  static_cast<std::ostream*>(png_get_io_ptr(png))->write(reinterpret_cast<const char*>(data),
                                                         static_cast<std::streamsize>(length));
}
void flush_stream(png_structp png) { static_cast<std::ostream*>(png_get_io_ptr(png))->flush(); }

/// Encodes an RGB image; returns false when libpng fails (it reports through longjmp, so
/// nothing here may own resources with destructors).
bool encode_png(std::ostream& out, const std::vector<png_bytep>& rows, uint32_t width, uint32_t height) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, write_to_stream, flush_stream);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

/// Height range of the layer over the 1st to 99th percentile, so that a few stray points
/// do not flatten the colours of everything else.
std::pair<double, double> height_range(const MlsMap& map, bool top) {
  std::vector<float> heights;
  map.for_each_cell([&](CellIndex, std::span<const Patch> p) { heights.push_back(top ? p.back().mean_m : p.front().mean_m); });
  if (heights.empty()) return {0.0, 1.0};
  const auto at = [&](double q) {
    auto it = heights.begin() + static_cast<std::ptrdiff_t>(q * double(heights.size() - 1));
    std::nth_element(heights.begin(), it, heights.end());
    return double(*it);
  };
  const double low = at(0.01), high = at(0.99);
  return {low, std::max(high, low + 1e-3)};
}

}  // namespace

std::optional<MlsLayer> parse_mls_layer(std::string_view name) {
  if (name == "top") return MlsLayer::top;
  if (name == "bottom") return MlsLayer::bottom;
  if (name == "class") return MlsLayer::classes;
  return std::nullopt;
}

void write_mls_png(const MlsMap& map, const std::filesystem::path& path, MlsLayer layer,
                   const TraversabilityConfig& config) {
  const auto bounds = map.cell_bounds();
  if (!bounds) throw IoError(path.string() + ": the map is empty, nothing to render");
  const auto width = static_cast<std::size_t>(int64_t{bounds->second.x} - bounds->first.x + 1);
  const auto height = static_cast<std::size_t>(int64_t{bounds->second.y} - bounds->first.y + 1);
  if (width * height > kMaxPixels)
    throw IoError(path.string() + ": " + std::to_string(width) + " x " + std::to_string(height) +
                  " cells is too large to render");
  // Not a structured binding: clang before 16 cannot capture one in the lambda below.
  const auto range = height_range(map, layer != MlsLayer::bottom);
  const double low = range.first, high = range.second;
  std::vector<png_byte> pixels(width * height * 3, 0);
  map.for_each_cell([&](CellIndex cell, std::span<const Patch> patches) {
    Rgb colour;
    if (layer == MlsLayer::classes) {
      colour = extended_cell(map, cell).cell_class == ExtendedClass::gap
                   ? kGapColour
                   : class_colour(classify_patch(map, cell, patches.size() - 1, config));
    } else {
      const double z = layer == MlsLayer::top ? patches.back().mean_m : patches.front().mean_m;
      colour = height_colour((z - low) / (high - low));
    }
    const std::size_t row = static_cast<std::size_t>(bounds->second.y - cell.y);  // north up
    png_byte* pixel = &pixels[(row * width + static_cast<std::size_t>(cell.x - bounds->first.x)) * 3];
    pixel[0] = colour.r;
    pixel[1] = colour.g;
    pixel[2] = colour.b;
  });
  std::vector<png_bytep> rows(height);
  for (std::size_t r = 0; r < height; ++r) rows[r] = &pixels[r * width * 3];
  detail::write_atomically(path, [&](std::ostream& out) {
    if (!encode_png(out, rows, static_cast<uint32_t>(width), static_cast<uint32_t>(height)))
      throw IoError(path.string() + ": PNG encoding failed");
  });
}

}  // namespace octoray
